#pragma once
// One state point of a sweep, run in-process through the very subcommand the CLI runs: the
// options are parsed and checked by the subcommand's own CLI11 app, and the result is the
// subcommand's own --json object, caught on this thread (output.hpp's Capture) instead of
// printed.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace restitution::cli {

// The solvers a sweep runs.
const std::vector<std::string>& sweep_solvers();

// The options of a point that a sweep refuses: they write files or choose how one run is
// reported (each point's result is its stored JSON), or they are the run's, not the point's
// (--threads: a sweep runs one thread per solver).
bool is_run_option(const std::string& key);

// The point's state: {"solver": ..., "options": every option of the solver, the given ones
// applied and the rest at their defaults, run options left out}. InputError naming
// "options.<key>" (or "solver") when the subcommand would refuse them, with its message.
nlohmann::json resolve_point(const std::string& solver, const nlohmann::json& given);

// The given options as command-line arguments: true flags as "--key", numbers in their
// shortest round-trip form, strings as they are.
std::vector<std::string> point_arguments(const nlohmann::json& given);

struct PointOutcome {
  enum class Status { done, failed, interrupted } status = Status::failed;
  nlohmann::json state;   // resolve_point()'s
  nlohmann::json result;  // the --json object without timing, peak_memory_mb, provenance,
                          // threads_used
  nlohmann::json timing;  // its timing block and threads_used
  std::string error;      // failed: the one line the CLI prints after "error: "
};
// Runs the point on this thread (one thread: set_max_threads(1) for its duration).
PointOutcome solve_point(const std::string& solver, const nlohmann::json& given);

}  // namespace restitution::cli
