#pragma once
// What the solvers' runners share: the record directory, a large run's note, the text summary
// from the result schema, and the loop over thermal draws (CLI, sweeps and Python run it).
#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "restitution/chain.hpp"
#include "restitution/errors.hpp"
#include "restitution/observer.hpp"
#include "restitution/points.hpp"
#include "restitution/schema.hpp"
#include "restitution/thermal.hpp"
#include "restitution/vocabulary.hpp"

namespace restitution::run {

// Creates `out` (and parents); InputError naming "out" when it cannot, or when it exists and holds
// files and `force` is not given: results are never overwritten silently.
std::filesystem::path record_directory(const std::string& out, bool force);

// Before a hard-wall run of n particles: refuses (InputError naming "n") when its memory
// estimate exceeds what the machine has available, and with `notes` says on stderr how long and
// how much it will take when that is more than a minute (docs/performance.md's rates).
void announce_large_run(std::size_t n, bool extended, bool convolution, bool notes);

// Runs f; a recorder's InputError names its parameter, record_dt: the point names its field,
// record-dt.
template <class F>
auto record_dt_as_field(F&& f) {
  try {
    return f();
  } catch (const InputError& e) {
    if (e.field() != "record_dt") throw;
    throw InputError("record-dt", e.message());
  }
}

// The context's observer for one run, or none.
std::unique_ptr<Observer> observer_for(const RunContext& ctx, const std::string& what,
                                       double velocity);

// The text summary: one line per field marked `summary` in the schema, "name value unit  doc".
template <class R>
std::string summary_text(const R& result) {
  std::string text;
  for (const Field<R>& f : fields<R>()) {
    if (!f.summary || f.is_array()) continue;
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
    const std::string unit = *f.unit ? std::string(" ") + f.unit : std::string();
    text += fmt::format("  {:<28} {:<24} {}\n", f.name, value + unit, f.doc);
  }
  return text;
}

// One thermal draw's outcome.
struct ThermalDraw {
  double eta = 0, e = 0;
  std::size_t collisions = 0;
  StopReason stop_reason = StopReason::receded;
};

struct ThermalDraws {
  std::vector<double> eta, e;
  std::vector<std::size_t> collisions;
  std::size_t not_final = 0;
  bool interrupted = false;  // a draw or should_stop stopped the loop (its draw not counted)
};

// Draws seeds seed .. seed + samples - 1 through `one`, in order; after each, `on_draw(seed,
// draw)` (a CSV row) and `progress(fraction, text)`. Stops, interrupted, when a draw was
// interrupted or `should_stop` says so between draws.
ThermalDraws thermal_draws(std::uint64_t seed, std::size_t samples,
                           const std::function<ThermalDraw(std::uint64_t)>& one,
                           const std::function<void(std::uint64_t, const ThermalDraw&)>& on_draw,
                           const std::function<bool()>& should_stop,
                           const std::function<void(double, const std::string&)>& progress);

// `--samples N` of a point (hard, collide): the draws, thermal_samples.csv and its histogram with
// `out` given, and the summary (JSON and text). `base` holds the keys the result starts from
// (metadata and the solver's own).
RunOutcome thermal_samples_outcome(const PointOptions& p, const RunContext& ctx, const Chain& chain,
                                   double mass, double velocity, nlohmann::json base,
                                   const std::function<ThermalDraw(std::uint64_t)>& one);

}  // namespace restitution::run
