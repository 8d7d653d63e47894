#include "run_support.hpp"

#include <chrono>
#include <cstdio>
#include <optional>

#include "chain_fields.hpp"
#include "restitution/errors.hpp"
#include "restitution/files.hpp"

namespace restitution::run {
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

std::string shortest(double x) {
  return fmt::format("{}", x);
}

}  // namespace

std::filesystem::path record_directory(const std::string& out, bool force) {
  const std::filesystem::path dir(out);
  std::error_code ec;
  if (!force && std::filesystem::is_directory(dir, ec) && !std::filesystem::is_empty(dir, ec))
    throw InputError("out", out + " exists and holds files; add --force to overwrite them");
  std::filesystem::create_directories(dir, ec);
  if (ec) throw InputError("out", "cannot create " + out + ": " + ec.message());
  return dir;
}

void announce_large_run(std::size_t n, bool extended, bool convolution, bool notes) {
  const double dn = static_cast<double>(n);
  // Peak memory per particle as measured (docs/performance.md): the modes engine's arrays, or
  // the convolution engine's (0.54 GB at n = 10^6, 3.3 GB at 10^7, 200 B per particle and less
  // from 10^8: the per-segment work space stops growing at 2^24 points).
  const double conv_bytes = dn <= 1e6 ? 560.0 : dn <= 1e7 ? 340.0 : 200.0;
  const double bytes = (convolution ? conv_bytes : extended ? 240.0 : 120.0) * dn;
  // (Below 64 MB no machine runs short; a sweep of small points skips reading /proc.)
  const double available = bytes > 64e6 ? available_memory() : 0.0;
  if (available > 0 && bytes > available) {
    throw InputError("n", fmt::format("n = {} needs ~{:.1f} GB of memory, {:.1f} GB available", n,
                                      bytes * 1e-9, available * 1e-9));
  }
  if (convolution) {
    // ~0.87 n impacts at 40-150 us each (O(W^2) per impact, O(log^2 n) per grid cell).
    const double fastest = 40e-6 * 0.87 * dn, slowest = 150e-6 * 0.87 * dn;
    if (fastest > 60 && notes) {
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
  if (fastest > 60 && notes) {
    std::fprintf(stderr,
                 "note: n = %zu: ~%.2g impact-mode steps, about %s to %s, ~%.1f GB of memory "
                 "(O(n^2) time, O(n) memory)\n",
                 n, steps, duration_text(fastest).c_str(), duration_text(slowest).c_str(),
                 bytes * 1e-9);
  }
}

std::unique_ptr<Observer> observer_for(const RunContext& ctx, const std::string& what,
                                       double velocity) {
  return ctx.observer ? ctx.observer(what, velocity) : nullptr;
}

ThermalDraws thermal_draws(std::uint64_t seed, std::size_t samples,
                           const std::function<ThermalDraw(std::uint64_t)>& one,
                           const std::function<void(std::uint64_t, const ThermalDraw&)>& on_draw,
                           const std::function<bool()>& should_stop,
                           const std::function<void(double, const std::string&)>& progress) {
  ThermalDraws out;
  for (std::size_t i = 0; i < samples; ++i) {
    // (Short draws may never reach an observer's poll: the loop asks between them too.)
    if (should_stop && should_stop()) {
      out.interrupted = true;
      break;
    }
    const std::uint64_t s = seed + i;
    const ThermalDraw r = one(s);
    if (r.stop_reason == StopReason::interrupted) {
      out.interrupted = true;
      break;
    }
    if (!is_final(r.stop_reason)) ++out.not_final;
    out.eta.push_back(r.eta);
    out.e.push_back(r.e);
    out.collisions.push_back(r.collisions);
    if (on_draw) on_draw(s, r);
    if (progress)
      progress(static_cast<double>(i + 1) / static_cast<double>(samples),
               "draw " + std::to_string(i + 1) + " of " + std::to_string(samples));
  }
  return out;
}

RunOutcome thermal_samples_outcome(const PointOptions& p, const RunContext& ctx, const Chain& chain,
                                   double mass, double velocity, nlohmann::json base,
                                   const std::function<ThermalDraw(std::uint64_t)>& one) {
  const double temperature = p.number("temperature");
  const std::uint64_t seed = p.count("thermal-seed");
  const std::size_t samples = p.size("samples");
  std::optional<files::StreamFile> csv;
  std::filesystem::path dir;
  if (p.given("out")) {
    dir = record_directory(p.text("out"), p.flag("force"));
    csv.emplace(dir / "thermal_samples.csv", files::OutputRule{"out", "CSV file", true, nullptr});
    csv->out() << ctx.csv_comment << "seed,eta,e,collisions,stop_reason\n";
    csv->out().precision(17);
  }
  const auto started = std::chrono::steady_clock::now();
  const ThermalDraws draws = thermal_draws(
      seed, samples, one,
      [&](std::uint64_t s, const ThermalDraw& r) {
        if (!csv) return;
        csv->out() << s << ',' << r.eta << ',' << r.e << ',' << r.collisions << ','
                   << to_string(r.stop_reason) << '\n';
        csv->flush();  // a killed run keeps every draw; a lost one stops it
      },
      ctx.should_stop, ctx.progress);
  RunOutcome out;
  if (draws.interrupted) {
    out.stop_reason = StopReason::interrupted;
    out.doc = nullptr;
    return out;
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const ThermalSummary sum = summarize_thermal(draws.eta, draws.e, temperature, mass, velocity);
  if (csv) {
    csv->close();
    out.figure_failed =
        !(ctx.figure &&
          ctx.figure("plot_beyond.py",
                     {"histogram", (dir / "thermal_samples.csv").string(),
                      (dir / "thermal_histogram").string(), chain.name, shortest(temperature)}));
  }
  nlohmann::json doc = std::move(base);
  doc.update(thermal_json(p));
  doc["samples"] = sum.samples;
  doc["eta_mean"] = sum.eta_mean;
  doc["eta_std"] = sum.eta_std;
  doc["eta_quantiles"] = {{"q05", sum.eta_quantiles[0]},
                          {"q25", sum.eta_quantiles[1]},
                          {"q50", sum.eta_quantiles[2]},
                          {"q75", sum.eta_quantiles[3]},
                          {"q95", sum.eta_quantiles[4]}};
  doc["velocity_ratio_mean"] = sum.velocity_ratio_mean;
  doc["p_eta_above_1"] = sum.p_eta_above_1;
  doc["tasaki_ratio"] = sum.tasaki_ratio;
  doc["not_final"] = draws.not_final;
  doc["timing"] = {{"samples_s", seconds}};
  out.doc = std::move(doc);
  out.summary =
      fmt::format("thermal samples: {} at T = {} (seeds {} .. {})\n", chain.name, temperature, seed,
                  seed + samples - 1) +
      fmt::format("  samples              {}\n", sum.samples) +
      fmt::format("  eta_mean             {:.12g}   eta_std {:.6g}\n", sum.eta_mean, sum.eta_std) +
      fmt::format(
          "  eta_quantiles        5% {:.9g}  25% {:.9g}  50% {:.9g}  75% {:.9g}  95% {:.9g}\n",
          sum.eta_quantiles[0], sum.eta_quantiles[1], sum.eta_quantiles[2], sum.eta_quantiles[3],
          sum.eta_quantiles[4]) +
      fmt::format("  velocity_ratio_mean  {:.12g}\n", sum.velocity_ratio_mean) +
      fmt::format("  p_eta_above_1        {:.6g}\n", sum.p_eta_above_1) +
      fmt::format("  tasaki_ratio         {:.6g}   max (e - 1) / sqrt(T / (M v^2))\n",
                  sum.tasaki_ratio) +
      fmt::format("  time: {:.3f} s\n", seconds);
  out.stop_reason = draws.not_final ? StopReason::horizon : StopReason::receded;
  out.stopped = "a draw";
  return out;
}

}  // namespace restitution::run
