#include "thermal_options.hpp"

#include <fmt/core.h>

#include <fstream>
#include <optional>
#include <vector>

#include "chain_options.hpp"
#include "output.hpp"
#include "plotting.hpp"
#include "progress.hpp"
#include "provenance.hpp"
#include "restitution/errors.hpp"
#include "restitution/files.hpp"
#include "restitution/thermal.hpp"

namespace restitution::cli {

void ThermalCli::add_to(CLI::App& app) {
  const std::string group = "Thermal initial state";
  initial_opt = app.add_option("--initial", initial,
                               "Initial state: cold (the paper's: unstrained, at rest inside) or "
                               "thermal (every internal mode from the canonical ensemble at "
                               "--temperature; conventions.md)")
                    ->check(CLI::IsMember({"cold", "thermal"}))
                    ->default_str("cold")
                    ->group(group);
  temperature_opt =
      app.add_option("--temperature", temperature,
                     "Temperature T of the thermal state, k_B = 1 (m a^2/t0^2, = m v_c^2 at "
                     "v_c = 1)")
          ->check(number_in(0.0, std::numeric_limits<double>::infinity(), true, false))
          ->group(group);
  seed_opt = app.add_option("--thermal-seed", seed,
                            "Seed of the thermal draws (default 1; --seed is the random chain's)")
                 ->check(unsigned_integer())
                 ->group(group);
  samples_opt = app.add_option("--samples", samples,
                               "Independent draws, seeds S .. S + N - 1: their eta statistics "
                               "(with --out: thermal_samples.csv and a histogram)")
                    ->check(unsigned_integer(max_thermal_samples))
                    ->check(CLI::Range(std::size_t{1}, max_thermal_samples))
                    ->group(group);
}

void ThermalCli::check() const {
  if (!thermal()) {
    for (CLI::Option* o : {temperature_opt, seed_opt, samples_opt}) {
      if (o->count() > 0) throw InputError(o->get_name(), "needs --initial thermal");
    }
    return;
  }
  if (temperature_opt->count() == 0)
    throw InputError("--temperature", "--initial thermal needs a temperature");
}

nlohmann::json ThermalCli::json() const {
  if (!thermal()) return {{"initial", "cold"}};
  return {{"initial", "thermal"}, {"temperature", temperature}, {"thermal_seed", seed}};
}

int ThermalCli::run_samples(const std::function<ThermalSample(std::uint64_t)>& one,
                            const Chain& chain, double mass, double velocity, bool json, bool jsonl,
                            const CLI::App& app, const std::string& out, bool force,
                            const nlohmann::json& extra) const {
  std::optional<files::StreamFile> csv;
  std::filesystem::path dir;
  if (!out.empty()) {
    dir = record_directory(out, force);
    csv.emplace(dir / "thermal_samples.csv", files::OutputRule{"--out", "CSV file", true, nullptr});
    csv->out() << provenance_comment() << "seed,eta,e,collisions,stop_reason\n";
    csv->out().precision(17);
  }
  ProgressLine line("thermal samples");
  const Stopwatch clock;
  const run::ThermalDraws draws = run::thermal_draws(
      seed, samples, one,
      [&](std::uint64_t s, const ThermalSample& r) {
        if (!csv) return;
        csv->out() << s << ',' << r.eta << ',' << r.e << ',' << r.collisions << ','
                   << to_string(r.stop_reason) << '\n';
        csv->flush();  // a killed run keeps every draw; a lost one stops it
      },
      [] { return interrupted(); },
      [&](double fraction, const std::string& text) { line.update(fraction, text); });
  if (draws.interrupted) return exit_code(StopReason::interrupted, "the samples");
  const std::size_t not_final = draws.not_final;
  const ThermalSummary sum = summarize_thermal(draws.eta, draws.e, temperature, mass, velocity);
  bool drawn = true;
  if (csv) {
    csv->close();
    drawn = run_script("plot_beyond.py", {"histogram", (dir / "thermal_samples.csv").string(),
                                          (dir / "thermal_histogram").string(), chain.name,
                                          format_number(temperature)});
  }
  if (json || jsonl) {
    nlohmann::json doc = metadata(chain, velocity, app);
    doc.update(extra);
    doc.update(this->json());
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
    doc["not_final"] = not_final;
    doc["timing"] = {{"samples_s", clock.seconds()}};
    print_json(doc, jsonl);
  } else {
    fmt::print("thermal samples: {} at T = {} (seeds {} .. {})\n", chain.name, temperature, seed,
               seed + samples - 1);
    fmt::print("  samples              {}\n", sum.samples);
    fmt::print("  eta_mean             {:.12g}   eta_std {:.6g}\n", sum.eta_mean, sum.eta_std);
    fmt::print("  eta_quantiles        5% {:.9g}  25% {:.9g}  50% {:.9g}  75% {:.9g}  95% {:.9g}\n",
               sum.eta_quantiles[0], sum.eta_quantiles[1], sum.eta_quantiles[2],
               sum.eta_quantiles[3], sum.eta_quantiles[4]);
    fmt::print("  velocity_ratio_mean  {:.12g}\n", sum.velocity_ratio_mean);
    fmt::print("  p_eta_above_1        {:.6g}\n", sum.p_eta_above_1);
    fmt::print("  tasaki_ratio         {:.6g}   max (e - 1) / sqrt(T / (M v^2))\n",
               sum.tasaki_ratio);
    fmt::print("  time: {:.3f} s\n", clock.seconds());
  }
  if (!drawn) return 1;
  return exit_code(not_final ? StopReason::horizon : StopReason::receded, "a draw");
}

}  // namespace restitution::cli
