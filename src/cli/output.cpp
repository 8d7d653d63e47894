#include "output.hpp"

#include <fmt/format.h>
#include <sys/resource.h>

#include <cstdio>

#include "restitution/errors.hpp"
#include "restitution/version.hpp"
#include "run/run_support.hpp"

namespace restitution::cli {

void print_json(const nlohmann::json& doc, bool one_line) {
  std::puts((one_line ? doc.dump() : doc.dump(2)).c_str());
}

std::filesystem::path record_directory(const std::string& out, bool force) {
  try {
    return run::record_directory(out, force);
  } catch (const InputError& e) {  // (the library names the field; the front end the flag)
    throw InputError("--out", e.message());
  }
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

int exit_code(StopReason reason, const char* what) {
  if (is_final(reason)) return 0;
  std::fprintf(stderr,
               "warning: %s stopped (%s) before the interaction was proved over; eta is not "
               "final\n",
               what, to_string(reason));
  return reason == StopReason::interrupted ? 130 : 3;
}

}  // namespace restitution::cli
