#pragma once
// The subcommands of build/restitution. Each registers its options on the parent app and runs
// after a successful parse, returning the process exit code.
#include <CLI/CLI.hpp>
#include <memory>

namespace restitution::cli {

class Command {
 public:
  virtual ~Command() = default;
  virtual CLI::App* app() const = 0;
  // The options together: every combination and choice the parse alone cannot judge, without
  // reading files or building chains (throws InputError). run() does it first.
  virtual void check() const = 0;
  // 0 ok; 2 bad input (thrown as InputError); 3 not proved over; 130 interrupted.
  virtual int run() = 0;
};

std::unique_ptr<Command> make_beyond_command(CLI::App& parent);
std::unique_ptr<Command> make_reproduce_command(CLI::App& parent);
std::unique_ptr<Command> make_schema_command(CLI::App& parent);
std::unique_ptr<Command> make_sweep_command(CLI::App& parent);

}  // namespace restitution::cli
