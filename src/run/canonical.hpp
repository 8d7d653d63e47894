#pragma once
// A state point's identity: its canonical JSON and the SHA-256 of that text.
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace restitution::run {

// The one text of a JSON value that equal values share: keys sorted, no whitespace, UTF-8,
// integers as integers, a number with an integral value below 2^53 written as an integer (a
// TOML `k = 1.0` and the default "1" are the same point), other numbers in their shortest
// round-trip form.
std::string canonical_json(const nlohmann::json& value);

// SHA-256 of the bytes, as 64 lower-case hex digits (OpenSSL's libcrypto).
std::string sha256_hex(std::string_view bytes);

}  // namespace restitution::run

namespace restitution::sweep {
using run::canonical_json;  // (the sweep's store keys and meta are written with it)
using run::sha256_hex;
}  // namespace restitution::sweep
