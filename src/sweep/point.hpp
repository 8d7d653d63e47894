#pragma once
// One state point of a sweep: the spec's options made the solver's point (points.hpp) and run
// on this thread through the solver table. The stored result is the solver's own JSON document,
// the one the CLI prints with --json for the same options.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "restitution/points.hpp"

namespace restitution::sweep {

// The solvers a sweep runs (the table's entries that sweep).
std::vector<std::string> sweep_solvers();

// The sweep's point of `solver` for the spec's options. InputError naming "options.<key>" (or
// "solver") when the solver refuses them.
Point sweep_point(const std::string& solver, const nlohmann::json& given);

// The point's identity (Point::identity()), errors as sweep_point's.
nlohmann::json resolve_point(const std::string& solver, const nlohmann::json& given);

struct PointOutcome {
  enum class Status { done, failed, interrupted } status = Status::failed;
  nlohmann::json state;   // resolve_point()'s
  nlohmann::json result;  // the solver's JSON without timing and threads_used
  nlohmann::json timing;  // its timing block and threads_used
  std::string error;      // failed: one line, "options.<key>: message"
};
// Runs the point on this thread (one thread: set_max_threads(1) for its duration); should_stop
// (may be empty) is polled by the solver and stops it, interrupted.
PointOutcome solve_point(const std::string& solver, const nlohmann::json& given,
                         const std::function<bool()>& should_stop = {});

}  // namespace restitution::sweep
