#include "output.hpp"

#include <sys/resource.h>

#include <cstdio>

#include "restitution/errors.hpp"
#include "restitution/version.hpp"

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

// The high-water mark of this process's own memory (VmHWM). ru_maxrss would also count the
// parent's pages inherited up to exec (a Python parent's, say).
double peak_memory_mb() {
  std::FILE* status = std::fopen("/proc/self/status", "r");
  if (status != nullptr) {
    char line[256];
    long kib = -1;
    while (std::fgets(line, sizeof line, status) != nullptr) {
      if (std::sscanf(line, "VmHWM: %ld kB", &kib) == 1) break;
    }
    std::fclose(status);
    if (kib >= 0) return static_cast<double>(kib) / 1024.0;
  }
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB on Linux
}

nlohmann::json metadata(const Chain& chain, double velocity) {
  return {{"chain", chain.name},
          {"velocity", velocity},
          {"peak_memory_mb", peak_memory_mb()},
          {"version", version},
          {"units", units_json()}};
}

int exit_code(StopReason reason, const char* what) {
  if (is_final(reason)) return 0;
  std::fprintf(stderr,
               "warning: %s stopped (%s) before the interaction was proved over; eta is not "
               "final\n",
               what, to_string(reason));
  return reason == StopReason::interrupted ? 130 : 3;
}

}  // namespace restitution::cli
