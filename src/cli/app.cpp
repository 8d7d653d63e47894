#include "app.hpp"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "git_hash.hpp"
#include "progress.hpp"
#include "provenance.hpp"
#include "restitution/errors.hpp"
#include "restitution/files.hpp"
#include "restitution/schema.hpp"
#include "restitution/threads.hpp"
#include "restitution/version.hpp"
#include "solver_command.hpp"

namespace restitution::cli {

// One line, and not a novel: control characters as spaces, a long message cut in the middle
// (a value given on the command line can be megabytes long).
std::string one_line(std::string message) {
  for (char& c : message) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = ' ';
  }
  constexpr std::size_t most = 400;
  if (message.size() > most)
    message = message.substr(0, 300) + " ... " + message.substr(message.size() - 80);
  return message;
}

namespace {

// The library names its parameters ("zeta", "mass_spread"); where the command has the option
// of that name, the message names the flag. ("chain" is the chain as a whole, however given.)
std::string field_as_flag(const CLI::App& command, const std::string& field) {
  if (field.empty() || field == "chain" ||
      field.find_first_not_of("abcdefghijklmnopqrstuvwxyz_-") != std::string::npos)
    return field;
  std::string flag = "--" + field;
  for (char& c : flag) c = c == '_' ? '-' : c;
  return command.get_option_no_throw(flag) != nullptr ? flag : field;
}

}  // namespace

std::string error_line(const CLI::App& command, const InputError& e) {
  return one_line(field_as_flag(command, e.field()) + ": " + e.message());
}

int run(int argc, const char* const* argv, bool check_only) {
  record_invocation(argc, argv);
  CLI::App app{
      "restitution: the coefficient of restitution of one-dimensional harmonic chains hitting a\n"
      "wall, computed exactly by normal-mode dynamics (paper: \"Coefficient of restitution for\n"
      "one-dimensional harmonic solids\"). Units: m = a = v_c = 1 by default; times in t0 (= "
      "a/v_c\nat the default --velocity 1).\n"
      "Run `restitution <command> --help` for a command's options.",
      "restitution"};
  // Every option keeps its default as a string, for the `params` of a JSON result (set before
  // any option or subcommand exists: they copy it).
  app.option_defaults()->always_capture_default();
  app.set_version_flag("--version", std::string("restitution ") + version + " (commit " +
                                        RESTITUTION_GIT_HASH + ", isa: " + instruction_set() + ")");
  app.add_option_function<int>(
         "--threads", [](const int& t) { set_max_threads(t); },
         option_help(OptionGroup::chain, "threads"))
      ->check(CLI::Range(0, 1024));
  app.fallthrough();  // --threads after the subcommand too
  app.require_subcommand(1);
  std::vector<std::unique_ptr<Command>> commands;
  // The solvers' subcommands, from the solver table (points.hpp), then the others.
  for (const Solver& s : solvers()) commands.push_back(make_solver_command(app, s));
  commands.push_back(make_beyond_command(app));
  commands.push_back(make_reproduce_command(app));
  commands.push_back(make_schema_command(app));
  commands.push_back(make_sweep_command(app));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return check_only ? 0 : app.exit(e);  // --help, --version
    std::fprintf(stderr, "error: %s\n", one_line(e.what()).c_str());
    return 2;
  }
  Command* chosen = nullptr;
  for (auto& command : commands) {
    if (command->app()->parsed()) chosen = command.get();
  }
  if (chosen == nullptr) return 2;
  try {
    if (check_only) {
      chosen->check();
      return 0;
    }
    const int code = chosen->run();
    files::flush_stdout();  // a result lost on the way out (a full device) is not a success
    return code;
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", error_line(*chosen->app(), e).c_str());
    return 2;
  } catch (const Interrupted& e) {  // before a solver had a result to print
    std::fprintf(stderr, "%s (signal %d)\n", e.what(), interrupt_signal());
    return 130;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: internal: %s\n", one_line(e.what()).c_str());
    return 1;
  }
}

}  // namespace restitution::cli
