#pragma once
// What the subcommands' output shares: the record directory, memory, printing a JSON result, and
// the exit code of a run that did not reach its proof.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "restitution/vocabulary.hpp"
#include "run/chain_fields.hpp"

namespace restitution::cli {

// Creates --out (and parents); InputError naming --out when it cannot, or when it exists and
// holds files and `force` (--force) is not given: results are never overwritten silently.
std::filesystem::path record_directory(const std::string& out, bool force);
using run::Stopwatch;
using run::units_json;  // the units block of a JSON result (docs/conventions.md)
// Peak resident memory of this process so far (MB).
double peak_memory_mb();

// A JSON result on stdout: indented, or on one line (--jsonl, one result per line).
void print_json(const nlohmann::json& doc, bool one_line);

// The exit code of a finished run: 0 when the result is final, else one warning line on stderr
// ("<what> stopped (<reason>) before ...; eta is not final") and 3 (130 when interrupted).
int exit_code(StopReason reason, const char* what = "the run");

}  // namespace restitution::cli
