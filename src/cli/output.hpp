#pragma once
// What every subcommand's output shares: the record directory, the metadata of a JSON result,
// the text summary from the result schema, timing, memory, and the exit code of a run that did
// not reach its proof.
#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "restitution/chain.hpp"
#include "restitution/schema.hpp"
#include "restitution/vocabulary.hpp"

namespace restitution::cli {

// Creates --out (and parents); InputError naming --out when it cannot, or when it exists and
// holds files and `force` (--force) is not given: results are never overwritten silently.
std::filesystem::path record_directory(const std::string& out, bool force);
// The units block of every JSON result (docs/conventions.md).
// The units block of a JSON result; `velocity` is v_c in the input units (a/t0).
nlohmann::json units_json(double velocity = 1.0);
// Peak resident memory of this process so far (MB).
double peak_memory_mb();

// The keys every JSON result carries besides its result's fields: schema_version, params (the
// subcommand's resolved options), provenance, chain, velocity, version, units, peak_memory_mb
// (and the command's own, added by the command).
nlohmann::json metadata(const Chain& chain, double velocity, const CLI::App& app);
// A JSON result on stdout: indented, or on one line (--jsonl, one result per line). Under a
// Capture on this thread the result goes to the capture instead.
void print_json(const nlohmann::json& doc, bool one_line);

// A sweep runs the subcommands in-process, one per worker thread: while a Capture lives, this
// thread's print_json() stores the result in `into`, and its warnings, notes and progress lines
// stay off stderr (the sweep draws its own).
class Capture {
 public:
  explicit Capture(nlohmann::json* into);
  ~Capture();
  Capture(const Capture&) = delete;
  Capture& operator=(const Capture&) = delete;

 private:
  nlohmann::json* previous_;
};
bool quiet();  // this thread runs under a Capture

// The exit code of a finished run: 0 when the result is final, else one warning line on stderr
// ("<what> stopped (<reason>) before ...; eta is not final") and 3 (130 when interrupted).
int exit_code(StopReason reason, const char* what = "the run");

// Before a hard-wall run of n particles: refuses (InputError naming --n) when its memory
// estimate exceeds what the machine has available, and says on stderr how long and how much it
// will take when that is more than a minute: the normal-mode engine takes ~0.87 n^2 impact-mode
// steps of 2-10 ns each (docs/performance.md), ~120 bytes per mode (twice that in extended
// precision).
void announce_large_run(std::size_t n, bool extended, bool convolution = false);

// Seconds since construction.
class Stopwatch {
 public:
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// The text summary: one line per field marked `summary` in the schema, "name value unit  doc".
template <class R>
void print_summary(const R& result) {
  for (const Field<R>& f : fields<R>()) {
    if (!f.summary) continue;
    std::string value;
    std::visit(
        [&](auto member) {
          using T = std::decay_t<decltype(result.*member)>;
          const T& v = result.*member;
          if constexpr (std::is_same_v<T, double>) {
            value = std::isnan(v) ? "n/a" : fmt::format("{:.15g}", v);
          } else if constexpr (std::is_same_v<T, StopReason>) {
            value = to_string(v);
          } else if constexpr (std::is_same_v<T, std::size_t>) {
            value = std::to_string(v);
          }
        },
        f.member);
    if (f.is_array()) continue;
    const std::string unit = *f.unit ? std::string(" ") + f.unit : std::string();
    fmt::print("  {:<28} {:<24} {}\n", f.name, value + unit, f.doc);
  }
}

}  // namespace restitution::cli
