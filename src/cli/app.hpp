#pragma once
// The command line as a function: main() calls it, and so does the fuzzer of the option parsing
// (tests/fuzz/fuzz_options.cpp) with check_only, which parses and checks every option but runs
// nothing (no file is read, no chain built).
namespace restitution::cli {

// The process exit code: 0 done, 1 internal error, 2 bad input (one line on stderr), 3 not
// proved over, 130 interrupted. check_only: 0 when the options would be accepted.
int run(int argc, const char* const* argv, bool check_only = false);

}  // namespace restitution::cli
