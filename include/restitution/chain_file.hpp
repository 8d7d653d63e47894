#pragma once
// Chain files (JSON):
//
//   {"springs": [k_1, ..., k_{n-1}], "masses": [m_1, ..., m_n], "spacing": a, "name": "..."}
//
// masses optional (default 1 each), spacing optional (default 1), name optional.
#include <filesystem>
#include <string>

#include "restitution/chain.hpp"

namespace restitution {

// Throws InputError naming the field ("chain file", "springs", "masses[2]", ...).
Chain chain_from_json(const std::string& text, const std::string& source = "chain file");
Chain chain_from_file(const std::filesystem::path& path);

}  // namespace restitution
