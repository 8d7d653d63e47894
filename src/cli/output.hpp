#pragma once
// What every subcommand's output shares: the record directory, units, timing and memory.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace restitution::cli {

// Creates --out (and parents); InputError naming --out when it cannot.
std::filesystem::path record_directory(const std::string& out);
// The units block of every JSON result (conventions.md).
nlohmann::json units_json();
// Peak resident memory of this process so far (MB), from getrusage.
double peak_memory_mb();

}  // namespace restitution::cli
