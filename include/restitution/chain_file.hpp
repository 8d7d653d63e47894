#pragma once
// Chain files (JSON):
//
//   {"springs": [k_1, ..., k_{n-1}], "masses": [m_1, ..., m_n], "spacing": a, "name": "..."}
//
// masses optional (default 1 each), spacing optional (default 1), name optional. A key given
// twice, a value of the wrong type and nesting deeper than 64 levels are refused; files must be
// regular files of at most max_chain_file_bytes.
#include <cstdint>
#include <filesystem>
#include <string>

#include "restitution/chain.hpp"

namespace restitution {

inline constexpr std::uintmax_t max_chain_file_bytes = std::uintmax_t{1} << 30;  // 1 GiB

// Throws InputError naming the field ("chain file", "springs", "masses[2]", ...).
Chain chain_from_json(const std::string& text, const std::string& source = "chain file");
Chain chain_from_file(const std::filesystem::path& path);

}  // namespace restitution
