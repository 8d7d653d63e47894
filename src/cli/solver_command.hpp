#pragma once
// A solver's subcommand, the front end of its table entry (points.hpp): the parsed options
// become the solver's point, the library runs it, and the result is printed as JSON or as the
// text summary, with the exit code it calls for.
#include <CLI/CLI.hpp>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "restitution/points.hpp"

namespace restitution::cli {

// The subcommand of a solver of the table (points.hpp), built from its field list.
std::unique_ptr<Command> make_solver_command(CLI::App& parent, const Solver& solver);

// The options given on the command line, as the point's fields ({"n": "100", "record":
// ["impacts"], "reference": true}): text as CLI11 has it, the point types it.
nlohmann::json given_options(const Solver& solver, const CLI::App& command);

// The point of the parsed subcommand (InputError naming the field).
Point parsed_point(const Solver& solver, const CLI::App& command);

// The context of a run from the command line: the progress line (stopped by SIGINT), the
// plotting scripts, the provenance head of CSV files.
RunContext cli_context();

// Runs the parsed subcommand's point and prints its result: one JSON object (indented, or on
// one line with `one_line`) when `json`, else the summary. The exit code of the result.
int run_point_command(const Solver& solver, const CLI::App& command, bool json, bool one_line);

}  // namespace restitution::cli
