#pragma once
// What a result says about where it came from (JSON `provenance`, CSV comment headers) and with
// which options (JSON `params`): enough to rerun it and to tell two builds apart.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "restitution/checkpoint.hpp"

namespace restitution::cli {

// The JSON layout's version: 1 is the first with schema_version, params and provenance.
inline constexpr int json_schema_version = 1;

// Called once at startup: the command line and the start time that provenance_json() reports.
void record_invocation(int argc, const char* const* argv);

// This machine's name ("unknown" when it has none).
std::string host_name();

// version, git_hash (the commit built, "-dirty" with uncommitted changes), compiler, build_type,
// flags, isa, argv, host, start_time (UTC, ISO 8601).
nlohmann::json provenance_json();

// Every option of a parsed subcommand with its resolved value (the given one, else the default;
// null when it has neither), numbers as numbers, flags as booleans, lists as arrays; the output
// format flags (--json, --jsonl, --help) are left out.
nlohmann::json params_json(const CLI::App& app);

// A resumed run's `params` from its checkpoint, over params_json()'s (which would show the
// command line's defaults): n, velocity, the spectrum solver, max-impacts; the chain's other
// options (preset, k, ratio, seed, spread, mass-spread, chain) are null, the checkpoint holds the
// chain itself (the result's `chain` names it). The caller adds its solver's own options.
nlohmann::json resumed_params(const CheckpointInfo& info);

// The provenance as "# key: value" lines for the head of a CSV file.
std::string provenance_comment();

}  // namespace restitution::cli
