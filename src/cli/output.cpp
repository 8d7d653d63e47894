#include "output.hpp"

#include <fmt/format.h>
#include <sys/resource.h>

#include <cstdio>

#include "provenance.hpp"
#include "restitution/errors.hpp"
#include "restitution/version.hpp"

namespace restitution::cli {

namespace {
thread_local nlohmann::json* capture = nullptr;
}  // namespace

Capture::Capture(nlohmann::json* into) : previous_(capture) {
  capture = into;
}
Capture::~Capture() {
  capture = previous_;
}
bool quiet() {
  return capture != nullptr;
}

void print_json(const nlohmann::json& doc, bool one_line) {
  if (capture != nullptr) {
    *capture = doc;
    return;
  }
  std::puts((one_line ? doc.dump() : doc.dump(2)).c_str());
}

std::filesystem::path record_directory(const std::string& out, bool force) {
  const std::filesystem::path dir(out);
  std::error_code ec;
  if (!force && std::filesystem::is_directory(dir, ec) && !std::filesystem::is_empty(dir, ec))
    throw InputError("--out", out + " exists and holds files; add --force to overwrite them");
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError("--out", "cannot create " + out + ": " + ec.message());
  return dir;
}

nlohmann::json units_json(double velocity) {
  // t0 is the unit the springs (m/t0^2) and the velocity (a/t0) are given in; it is a/v_c only
  // when v_c is 1 in it.
  const std::string time = velocity == 1.0
                               ? std::string("t0 = a/v_c")
                               : fmt::format(
                                     "t0, the unit of the inputs (springs m/t0^2, velocity a/t0): "
                                     "v_c = {:.17g} a/t0, so a/v_c = {:.17g} t0",
                                     velocity, 1.0 / velocity);
  return {{"time", time},       {"length", "a"},          {"mass", "m"},
          {"velocity", "a/t0"}, {"energy", "m a^2/t0^2"}, {"spring", "m/t0^2"}};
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

namespace {

// MemAvailable of /proc/meminfo (bytes); 0 if unknown.
double available_memory() {
  std::FILE* f = std::fopen("/proc/meminfo", "r");
  if (f == nullptr) return 0;
  char line[256];
  long long kib = 0;
  while (std::fgets(line, sizeof line, f) != nullptr) {
    if (std::sscanf(line, "MemAvailable: %lld kB", &kib) == 1) break;
  }
  std::fclose(f);
  return static_cast<double>(kib) * 1024.0;
}

std::string duration_text(double seconds) {
  if (seconds < 3600) return fmt::format("{:.0f} min", seconds / 60);
  if (seconds < 86400 * 2) return fmt::format("{:.1f} h", seconds / 3600);
  return fmt::format("{:.0f} days", seconds / 86400);
}

}  // namespace

void announce_large_run(std::size_t n, bool extended, bool convolution) {
  const double dn = static_cast<double>(n);
  // Peak memory per particle as measured (docs/performance.md): the modes engine's arrays, or
  // the convolution engine's (0.54 GB at n = 10^6, 3.3 GB at 10^7, 200 B per particle and less
  // from 10^8: the per-segment work space stops growing at 2^24 points).
  const double conv_bytes = dn <= 1e6 ? 560.0 : dn <= 1e7 ? 340.0 : 200.0;
  const double bytes = (convolution ? conv_bytes : extended ? 240.0 : 120.0) * dn;
  // (Below 64 MB no machine runs short; a sweep of small points skips reading /proc.)
  const double available = bytes > 64e6 ? available_memory() : 0.0;
  if (available > 0 && bytes > available) {
    throw InputError("--n", fmt::format("n = {} needs ~{:.1f} GB of memory, {:.1f} GB available", n,
                                        bytes * 1e-9, available * 1e-9));
  }
  if (convolution) {
    // ~0.87 n impacts at 40-150 us each (O(W^2) per impact, O(log^2 n) per grid cell).
    const double fastest = 40e-6 * 0.87 * dn, slowest = 150e-6 * 0.87 * dn;
    if (fastest > 60 && !quiet()) {
      std::fprintf(stderr,
                   "note: n = %zu: ~%.2g impacts, about %s to %s, ~%.1f GB of memory "
                   "(convolution engine: O(n log^2 n) time, O(n) memory)\n",
                   n, 0.87 * dn, duration_text(fastest).c_str(), duration_text(slowest).c_str(),
                   bytes * 1e-9);
    }
    return;
  }
  const double steps = 0.87 * dn * dn * (extended ? 40.0 : 1.0);
  const double fastest = 2e-9 * steps, slowest = 10e-9 * steps;
  if (fastest > 60 && !quiet()) {
    std::fprintf(stderr,
                 "note: n = %zu: ~%.2g impact-mode steps, about %s to %s, ~%.1f GB of memory "
                 "(O(n^2) time, O(n) memory)\n",
                 n, steps, duration_text(fastest).c_str(), duration_text(slowest).c_str(),
                 bytes * 1e-9);
  }
}

nlohmann::json metadata(const Chain& chain, double velocity, const CLI::App& app) {
  return {{"schema_version", json_schema_version},
          {"params", params_json(app)},
          {"provenance", provenance_json()},
          {"chain", chain.name},
          {"velocity", velocity},
          // (In a sweep the process is shared by many points: its peak is no point's.)
          {"peak_memory_mb", quiet() ? nlohmann::json() : nlohmann::json(peak_memory_mb())},
          {"version", version},
          {"units", units_json(velocity)}};
}

int exit_code(StopReason reason, const char* what) {
  if (is_final(reason)) return 0;
  if (!quiet())
    std::fprintf(stderr,
                 "warning: %s stopped (%s) before the interaction was proved over; eta is not "
                 "final\n",
                 what, to_string(reason));
  return reason == StopReason::interrupted ? 130 : 3;
}

}  // namespace restitution::cli
