#pragma once
// The command line as a function: main() calls it, and so does the fuzzer of the option parsing
// (tests/fuzz/fuzz_options.cpp) with check_only, which parses and checks every option but runs
// nothing (no file is read, no chain built).
#include <CLI/CLI.hpp>
#include <string>

#include "restitution/errors.hpp"

namespace restitution::cli {

// The process exit code: 0 done, 1 internal error, 2 bad input (one line on stderr), 3 not
// proved over, 130 interrupted. check_only: 0 when the options would be accepted.
int run(int argc, const char* const* argv, bool check_only = false);

// A message as one line: control characters as spaces, a long one cut in the middle.
std::string one_line(std::string message);
// "field: message" for an InputError of a subcommand, the field as its flag where it has one.
std::string error_line(const CLI::App& command, const InputError& e);

}  // namespace restitution::cli
