#pragma once
// `restitution beyond`: the page beyond the paper (conventions.md, "Beyond the paper"), one
// function per section of the page. Each returns its part of beyond.md and the data its figure
// is drawn from (data/<name>.json); the command line adds the page's header, writes the files
// and draws the figures (scripts/plot_beyond.py).
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "restitution/chain.hpp"
#include "restitution/hard_wall.hpp"
#include "restitution/spectrum.hpp"

namespace restitution {

struct BeyondSettings {
  bool quick = false;  // smaller chains, fewer draws and speeds
  // Asked before each run (may be empty); true stops the section, which throws Interrupted
  // (errors.hpp). The runs themselves are not observed: each is short.
  std::function<bool()> stop_requested;
  // Called as a section moves on: the fraction of the page done and what runs now.
  std::function<void(double, const std::string&)> progress;
};

struct BeyondSection {
  std::string markdown;  // its part of beyond.md, the heading first
  nlohmann::json data;   // data/<name>.json
  // Runs whose result was not final: the command does not report success.
  std::vector<std::string> not_final;
};

// The chain of the thermal and bond sections, and its cold harmonic run (T = 0, v_c = 1): both
// sections compare with it.
struct BeyondChain {
  Chain chain;
  Spectrum spectrum;
  HardWallResult cold;
};
BeyondChain beyond_chain();

// e against n_A / n_B for two homogeneous chains colliding (exact): data two_chains.json.
BeyondSection beyond_two_chains(const BeyondSettings& settings);
// eta histograms of thermal draws at T = 0.01, 0.1, 1 m v_c^2, P(eta > 1), and the tail of
// Tasaki's variable as the draws grow: data thermal.json.
BeyondSection beyond_thermal(const BeyondSettings& settings, const BeyondChain& reference);
// eta(v) for each MD bond (yoshida4, default step), hard wall: data bonds.json.
BeyondSection beyond_bonds(const BeyondSettings& settings, const BeyondChain& reference);

}  // namespace restitution
