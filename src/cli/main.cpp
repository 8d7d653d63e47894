// build/restitution: the command-line front end. Bad input gives one line on stderr,
// "error: <field>: <message>", and exit code 2.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "progress.hpp"
#include "restitution/errors.hpp"
#include "restitution/schema.hpp"
#include "restitution/threads.hpp"
#include "restitution/version.hpp"

int main(int argc, char** argv) {
  using namespace restitution;
  cli::install_signal_handlers();
  CLI::App app{
      "restitution: the coefficient of restitution of one-dimensional harmonic chains hitting a\n"
      "wall, computed exactly by normal-mode dynamics (paper: \"Coefficient of restitution for\n"
      "one-dimensional harmonic solids\"). Units: m = a = v_c = 1 by default; times in t0 = "
      "a/v_c.\n"
      "Run `restitution <command> --help` for a command's options.",
      "restitution"};
  app.set_version_flag("--version",
                       std::string("restitution ") + version + " (isa: " + instruction_set() + ")");
  app.add_option_function<int>(
         "--threads", [](const int& t) { set_max_threads(t); },
         option_help(OptionGroup::chain, "threads"))
      ->check(CLI::Range(0, 1024));
  app.fallthrough();  // --threads after the subcommand too
  app.require_subcommand(1);
  std::vector<std::unique_ptr<cli::Command>> commands;
  commands.push_back(cli::make_hard_command(app));
  commands.push_back(cli::make_md_command(app));
  commands.push_back(cli::make_soft_command(app));
  commands.push_back(cli::make_spectrum_command(app));
  commands.push_back(cli::make_reproduce_command(app));
  commands.push_back(cli::make_schema_command(app));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::string message = e.what();
    for (char& c : message) {
      if (c == '\n') c = ' ';
    }
    std::fprintf(stderr, "error: %s\n", message.c_str());
    return 2;
  }
  try {
    for (auto& command : commands) {
      if (command->app()->parsed()) return command->run();
    }
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const Interrupted& e) {  // before a solver had a result to print
    std::fprintf(stderr, "%s (signal %d)\n", e.what(), cli::interrupt_signal());
    return 130;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: internal: %s\n", e.what());
    return 1;
  }
  return 2;
}
