#include "output.hpp"

#include <sys/resource.h>

#include "restitution/errors.hpp"

namespace restitution::cli {

std::filesystem::path record_directory(const std::string& out) {
  const std::filesystem::path dir(out);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError("--out", "cannot create " + out + ": " + ec.message());
  return dir;
}

nlohmann::json units_json() {
  return {{"time", "t0 = a/v_c (v_c = 1 by default)"},
          {"length", "a"},
          {"mass", "m"},
          {"velocity", "a/t0"},
          {"energy", "m a^2/t0^2"},
          {"spring", "m/t0^2"}};
}

double peak_memory_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

}  // namespace restitution::cli
