#pragma once
// The thermal initial state's options (`--initial thermal --temperature T --thermal-seed S
// --samples N`, thermal.hpp), shared by the subcommands with a thermal start, and for those whose
// workflow is still here (`md`, `soft`) the summary of N draws (ThermalSummary), a CSV of the
// draws and a histogram; the draws themselves are run::thermal_draws's.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "restitution/chain.hpp"
#include "restitution/vocabulary.hpp"
#include "run/run_support.hpp"

namespace restitution::cli {

using ThermalSample = run::ThermalDraw;

struct ThermalCli {
  std::string initial = "cold";
  double temperature = 0.0;
  std::uint64_t seed = 1;
  std::size_t samples = 1;
  CLI::Option *initial_opt = nullptr, *temperature_opt = nullptr, *seed_opt = nullptr,
              *samples_opt = nullptr;

  void add_to(CLI::App& app);
  bool thermal() const { return initial == "thermal"; }
  bool sampling() const { return thermal() && samples > 1; }
  void check() const;  // InputError naming the flag

  // N draws, seeds S .. S + N - 1: the summary on stdout (JSON with --json/--jsonl), and with
  // `out` non-empty thermal_samples.csv (a killed run keeps its rows) and thermal_histogram.png.
  // mass, velocity: Tasaki's M and v_c (thermal.hpp). Exit code as for one run.
  int run_samples(const std::function<ThermalSample(std::uint64_t)>& one, const Chain& chain,
                  double mass, double velocity, bool json, bool jsonl, const CLI::App& app,
                  const std::string& out, bool force, const nlohmann::json& extra) const;
  // The keys a thermal result adds to a run's JSON.
  nlohmann::json json() const;
};

}  // namespace restitution::cli
