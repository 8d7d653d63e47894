#include "reproduce/beyond.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "restitution/collide.hpp"
#include "restitution/errors.hpp"
#include "restitution/md.hpp"
#include "restitution/stats.hpp"
#include "restitution/thermal.hpp"

namespace restitution {
namespace {

using json = nlohmann::json;

void report(const BeyondSettings& settings, double done, const std::string& what) {
  if (settings.progress) settings.progress(done, what);
}

void stop_if_asked(const BeyondSettings& settings) {
  if (settings.stop_requested && settings.stop_requested()) throw Interrupted("beyond");
}

// The tail of s = (e - 1) / sqrt(T / (M v_c^2)) over the first N draws, N doubling up to all of
// them: the tail table's rows (into `tails`) and the data's tail_by_draws.
json tail_by_draws(const std::vector<double>& e, double t, double mass, std::size_t draws,
                   std::string& tails) {
  const double unit = std::sqrt(t / mass);
  json by_draws = json::array();
  for (std::size_t count = draws / 8; count <= draws; count *= 2) {
    std::vector<double> scaled;
    for (std::size_t i = 0; i < count; ++i) scaled.push_back((e[i] - 1) / unit);
    const double above = static_cast<double>(std::count_if(scaled.begin(), scaled.end(),
                                                           [](double x) { return x > 0; })) /
                         static_cast<double>(count);
    const double most = *std::max_element(scaled.begin(), scaled.end());
    tails += fmt::format("| {} | {} | {:.3f} | {:.3f} | {:.4f} | {:.3f} |\n", t, count,
                         quantile(scaled, 0.95), quantile(scaled, 0.99), above, most);
    by_draws.push_back({{"draws", count},
                        {"s_q95", quantile(scaled, 0.95)},
                        {"s_q99", quantile(scaled, 0.99)},
                        {"p_s_above_0", above},
                        {"max_s", most}});
  }
  return by_draws;
}

struct Bond {
  BondKind kind;
  const char* label;
  double alpha, beta, toda_b;
};

// One bond's row: eta at each speed of the grid; its table row goes into `section.markdown`.
json bond_sweep(const BeyondSettings& settings, const Chain& chain, const Bond& b,
                const std::vector<double>& grid, BeyondSection& section) {
  std::vector<double> v, eta;
  std::vector<std::string> stops;
  for (const double speed : grid) {
    stop_if_asked(settings);
    MdOptions o;
    o.integrator = Integrator::yoshida4;
    o.bond = b.kind;
    o.alpha = b.alpha;
    o.beta = b.beta;
    o.toda_b = b.toda_b;
    o.velocity = speed;
    const MdResult r = md(chain, o);
    v.push_back(o.velocity);
    eta.push_back(r.eta);
    stops.push_back(to_string(r.stop_reason));
    if (!is_final(r.stop_reason))
      section.not_final.push_back(std::string("md ") + b.label + " v " + format_number(o.velocity));
  }
  // The table's columns are the grid's speeds nearest (in log) to 0.01, 0.1, 1 and 2.
  const auto at = [&](double speed) {
    std::size_t best = 0;
    for (std::size_t i = 0; i < v.size(); ++i)
      if (std::abs(std::log(v[i] / speed)) < std::abs(std::log(v[best] / speed))) best = i;
    return fmt::format("{:.6f}", eta[best]);
  };
  std::string reasons;
  for (const std::string& r : stops)
    if (reasons.find(r) == std::string::npos) reasons += (reasons.empty() ? "" : ", ") + r;
  section.markdown += fmt::format("| {} | {} | {} | {} | {} | {} |\n", b.label, at(0.01), at(0.1),
                                  at(1.0), at(2.0), reasons);
  return {{"bond", to_string(b.kind)},
          {"label", b.label},
          {"velocity", v},
          {"eta", eta},
          {"stop_reason", stops}};
}

}  // namespace

BeyondChain beyond_chain() {
  Chain chain = homogeneous(20);
  Spectrum s = spectrum(chain);
  HardWallResult cold = hard_wall(chain, s);
  return {std::move(chain), std::move(s), std::move(cold)};
}

BeyondSection beyond_two_chains(const BeyondSettings& settings) {
  report(settings, 0.0, "two chains");
  const std::vector<std::size_t> sizes =
      settings.quick ? std::vector<std::size_t>{20, 40} : std::vector<std::size_t>{20, 40, 80, 160};
  BeyondSection section;
  section.data = {{"by_n1", json::object()}};
  section.markdown = "## Two homogeneous chains (exact): e against n_A / n_B\n\n";
  section.markdown +=
      "| n_A | n_B | n_A / n_B | e | collisions | contact time (t0) "
      "|\n|---|---|---|---|---|---|\n";
  for (const std::size_t n1 : sizes) {
    json rows = json::array();
    for (const std::size_t ratio : {1, 2, 3, 4, 5}) {
      const CollideResult r = collide(homogeneous(n1), homogeneous(ratio * n1));
      if (!is_final(r.stop_reason)) section.not_final.push_back("collide n1 " + std::to_string(n1));
      rows.push_back({{"n1", n1},
                      {"n2", ratio * n1},
                      {"n1_over_n2", 1.0 / static_cast<double>(ratio)},
                      {"restitution_coefficient", r.restitution_coefficient},
                      {"collisions", r.collisions},
                      {"contact_time", r.contact_time}});
      section.markdown +=
          fmt::format("| {} | {} | 1/{} | {:.6f} | {} | {:.3f} |\n", n1, ratio * n1, ratio,
                      r.restitution_coefficient, r.collisions, r.contact_time);
    }
    section.data["by_n1"][std::to_string(n1)] = rows;
  }
  return section;
}

BeyondSection beyond_thermal(const BeyondSettings& settings, const BeyondChain& reference) {
  const std::size_t draws = settings.quick ? 200 : 4000;
  const Chain& chain = reference.chain;
  BeyondSection section;
  section.data = {
      {"chain", chain.name}, {"cold_eta", reference.cold.eta}, {"temperatures", json::array()}};
  section.markdown = fmt::format(
      "\n## Thermal {} on a hard wall ({} draws each; cold eta = {:.9f})\n\n"
      "| T (m v_c^2) | eta mean | eta std | 5 % | 50 % | 95 % | P(eta > 1) | Tasaki ratio |\n"
      "|---|---|---|---|---|---|---|---|\n",
      chain.name, draws, reference.cold.eta);
  // The tail of s = (e - 1) / sqrt(T / (M v_c^2)), Tasaki's variable: its upper quantiles
  // settle as the draws grow, its sample maximum (the Tasaki ratio) keeps growing.
  std::string tails = fmt::format(
      "\nThe tail of s = (e - 1) / sqrt(T / (M v_c^2)) over the first N draws: the quantiles "
      "converge, the sample maximum (Tasaki ratio) grows with N.\n\n"
      "| T (m v_c^2) | N | s 95 % | s 99 % | P(s > 0) | max s |\n|---|---|---|---|---|---|\n");
  for (const double t : {0.01, 0.1, 1.0}) {
    report(settings, 0.3, "thermal T = " + format_number(t));
    std::vector<double> eta, e;
    for (std::size_t i = 0; i < draws; ++i) {
      stop_if_asked(settings);
      const HardWallResult r = hard_wall_thermal(chain, reference.spectrum, 1.0, t, 1 + i);
      if (!is_final(r.stop_reason)) section.not_final.push_back("thermal T " + format_number(t));
      eta.push_back(r.eta);
      e.push_back(r.velocity_ratio);
    }
    const ThermalSummary sum = summarize_thermal(eta, e, t, chain.total_mass(), 1.0);
    section.data["temperatures"].push_back({{"temperature", t},
                                            {"eta", eta},
                                            {"eta_mean", sum.eta_mean},
                                            {"eta_std", sum.eta_std},
                                            {"p_eta_above_1", sum.p_eta_above_1},
                                            {"tasaki_ratio", sum.tasaki_ratio}});
    section.markdown +=
        fmt::format("| {} | {:.6f} | {:.6f} | {:.6f} | {:.6f} | {:.6f} | {:.4f} | {:.3f} |\n", t,
                    sum.eta_mean, sum.eta_std, sum.eta_quantiles[0], sum.eta_quantiles[2],
                    sum.eta_quantiles[4], sum.p_eta_above_1, sum.tasaki_ratio);
    section.data["temperatures"].back()["tail_by_draws"] =
        tail_by_draws(e, t, chain.total_mass(), draws, tails);
  }
  section.markdown += tails;
  return section;
}

BeyondSection beyond_bonds(const BeyondSettings& settings, const BeyondChain& reference) {
  // Quarter decades from 0.01 to 1 (the table's columns among them), then up to 2.
  std::vector<double> grid;
  for (int q = 0; q <= 8; q += settings.quick ? 4 : 1)
    grid.push_back(0.01 * std::pow(10.0, q / 4.0));
  grid.push_back(std::sqrt(2.0));
  grid.push_back(2.0);
  const Chain& chain = reference.chain;
  BeyondSection section;
  section.data = {
      {"chain", chain.name}, {"harmonic_eta", reference.cold.eta}, {"bonds", json::array()}};
  section.markdown = fmt::format(
      "\n## eta(v) for each bond: {} (MD, yoshida4, default step), hard wall\n\n"
      "| bond | v = 0.01 | v = 0.1 | v = 1 | v = 2 | stop reasons |\n|---|---|---|---|---|---|\n",
      chain.name);
  for (const Bond& b : {Bond{BondKind::harmonic, "harmonic", 0, 0, 0},
                        Bond{BondKind::fpu_alpha, "fpu-alpha, alpha = -0.25", -0.25, 0, 0},
                        Bond{BondKind::fpu_beta, "fpu-beta, beta = 1", 0, 1.0, 0},
                        Bond{BondKind::toda, "toda, b = 1", 0, 0, 1.0},
                        Bond{BondKind::lennard_jones, "lennard-jones, eps = k a^2 / 72", 0, 0, 0},
                        Bond{BondKind::hertz, "hertz, k_H = 1", 0, 0, 0}}) {
    report(settings, 0.7, std::string("bond ") + to_string(b.kind));
    section.data["bonds"].push_back(bond_sweep(settings, chain, b, grid, section));
  }
  return section;
}

}  // namespace restitution
