// build/restitution: the command-line front end (app.hpp). Bad input gives one line on stderr,
// "error: <field>: <message>", and exit code 2.
#include "app.hpp"
#include "progress.hpp"

int main(int argc, char** argv) {
  restitution::cli::install_signal_handlers();
  return restitution::cli::run(argc, argv);
}
