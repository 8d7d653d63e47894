#include "canonical.hpp"

#include <openssl/evp.h>

#include <cmath>
#include <stdexcept>

namespace restitution::run {
namespace {

nlohmann::json normalised(const nlohmann::json& value) {
  if (value.is_object()) {
    nlohmann::json out = nlohmann::json::object();  // std::map: keys sorted
    for (const auto& [key, item] : value.items()) out[key] = normalised(item);
    return out;
  }
  if (value.is_array()) {
    nlohmann::json out = nlohmann::json::array();
    for (const nlohmann::json& item : value) out.push_back(normalised(item));
    return out;
  }
  if (value.is_number_float()) {
    const double x = value.get<double>();
    if (std::isfinite(x) && x == std::trunc(x) && std::abs(x) < 9007199254740992.0)
      return static_cast<long long>(x);
  }
  return value;
}

}  // namespace

std::string canonical_json(const nlohmann::json& value) {
  // dump(): no indentation, shortest round-trip doubles, UTF-8 kept as is.
  return normalised(value).dump(-1, ' ', false, nlohmann::json::error_handler_t::strict);
}

std::string sha256_hex(std::string_view bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest, &length, EVP_sha256(), nullptr) != 1)
    throw std::runtime_error("SHA-256 failed (OpenSSL)");
  static constexpr char hex[] = "0123456789abcdef";
  std::string text(2 * length, '0');
  for (unsigned int i = 0; i < length; ++i) {
    text[2 * i] = hex[digest[i] >> 4];
    text[2 * i + 1] = hex[digest[i] & 15];
  }
  return text;
}

}  // namespace restitution::run
