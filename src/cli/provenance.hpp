#pragma once
// What a result says about where it came from (run/provenance.hpp) and with which options (JSON
// `params`) for the subcommands that are not solvers' points (spectrum).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "run/chain_fields.hpp"
#include "run/provenance.hpp"

namespace restitution::cli {

using run::host_name;
using run::json_schema_version;
using run::provenance_comment;
using run::provenance_json;
using run::record_invocation;
using run::resumed_params;

// Every option of a parsed subcommand with its resolved value (the given one, else the default;
// null when it has neither), numbers as numbers, flags as booleans, lists as arrays; the output
// format flags (--json, --jsonl, --help) are left out.
nlohmann::json params_json(const CLI::App& app);

}  // namespace restitution::cli
