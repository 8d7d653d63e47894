// The claims of paper Sec. IV: the cushioned chain (Figs. 6-11).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "reproduce/claims.hpp"
#include "restitution/chain.hpp"
#include "restitution/hard_wall.hpp"
#include "restitution/recorders.hpp"
#include "restitution/spectrum.hpp"
#include "restitution/stats.hpp"

namespace restitution::reproduction {
namespace {

// The end of the homogeneous-like phase of a cushioned chain: the first impact p >= 2 whose
// interval dt_p leaves the plateau (median of dt_2 .. dt_{f/4}) by more than 3%. Returns p
// (1-based) or 0 if the plateau never breaks.
std::size_t plateau_break(const std::vector<double>& dt) {
  const std::size_t last = std::max<std::size_t>(2, dt.size() / 4);
  if (dt.size() < 3) return 0;
  const double plateau = median(std::vector<double>(dt.begin() + 1, dt.begin() + last));
  for (std::size_t i = 1; i < dt.size(); ++i)
    if (std::abs(dt[i] / plateau - 1.0) > 0.03) return i + 1;
  return 0;
}

}  // namespace

void section4_sweeps(Context& ctx) {
  const bool quick = ctx.settings.quick;
  std::vector<double> ratios = log_space(0.01, 1.0, quick ? 100 : 400), etas;
  for (double r : ratios) etas.push_back(hard(cushioned(33, r)).eta);
  const double rho = spearman(ratios, etas);
  const double eta_one = etas.back();
  const double eta_min = *std::min_element(etas.begin(), etas.end());
  ctx.claims.add(
      "fig6_trend", "IV, Fig. 6",
      "n = 33: eta generally decreases as the cushion is made softer (k_w/k_s down)",
      "decreasing, deviates significantly from 1",
      json{{"spearman_ratio_eta", rho}, {"eta_min", eta_min}, {"eta_at_1", eta_one}},
      verdict(rho > 0.5 && eta_min < eta_one - 0.1),
      "Spearman correlation of eta with k_w/k_s above 0.5 and min eta below eta(1) - 0.1",
      "build/restitution hard --preset cushioned --n 33 --ratio R --json");
  ctx.out.figures["fig06"] = {{"ratio", ratios}, {"eta", etas}, {"n", 33}};

  std::vector<double> ns, eta_n;
  const std::vector<std::size_t> sizes = quick ? log_sizes(10, 1000, 60) : [] {
    std::vector<std::size_t> all;
    for (std::size_t n = 10; n <= 1000; ++n) all.push_back(n);
    return all;
  }();
  double small_sum = 0, large_sum = 0;
  int small_count = 0, large_count = 0;
  for (std::size_t n : sizes) {
    const double e = hard(cushioned(n, 0.2)).eta;
    ns.push_back(static_cast<double>(n));
    eta_n.push_back(e);
    if (n <= 100) small_sum += 1 - e, ++small_count;
    if (n >= 500) large_sum += 1 - e, ++large_count;
  }
  const double small = small_sum / small_count, large = large_sum / large_count;
  ctx.claims.add("fig7_persists", "IV, Fig. 7",
                 "k_w/k_s = 0.2: the deviation from eta = 1 persists to n = 1000", "persists",
                 json{{"mean_loss_n10_100", small}, {"mean_loss_n500_1000", large}},
                 verdict(large >= 0.5 * small),
                 "mean 1 - eta over n = 500..1000 at least half the mean over n = 10..100",
                 "build/restitution hard --preset cushioned --n N --ratio 0.2 --json");
  ctx.out.figures["fig07"] = {{"n", ns}, {"eta", eta_n}, {"ratio", 0.2}};
}

// Figs. 8-11: the n = 33, k_w/k_s = 0.2 cushioned chain; Fig. 9's times at large n.

void section4_cushion33(Context& ctx) {
  const Chain c = cushioned(33, 0.2);
  ModeEnergyRecorder energies(all_modes(c));
  FinalModeRecorder final_modes;
  TrajectoryRecorder trajectory(c, 0.02, 0.25);
  ObserverList rec{&energies, &final_modes, &trajectory, run_observer()};
  const HardWallResult r = hard_wall(c, spectrum(c), {}, &rec);
  require_final(r.stop_reason, "hard wall, " + c.name);
  const std::string cmd =
      "build/restitution hard --preset cushioned --n 33 --ratio 0.2 --record impacts,modes";
  const double k_w = c.springs.front();
  const double T_w = 33.0 / std::sqrt(k_w);
  const std::vector<double> dt = intervals(r);
  const std::size_t brk = plateau_break(dt);

  ctx.claims.add("fig9_impacts", "IV, Fig. 9", "n = 33, k_w/k_s = 0.2: f = 24 impacts", 24,
                 r.collisions, verdict(r.collisions == 24), "exactly", cmd);
  ctx.claims.add(
      "fig9_phases", "IV, Fig. 9",
      "two phases: homogeneous-like plateau for p = 1..13, over-compressed for p = "
      "14..24",
      14, brk, verdict(brk == 14),
      "the first p >= 2 with |dt_p / plateau - 1| > 3% (plateau: median dt_2..dt_f/4) is "
      "14",
      cmd,
      fmt::format("t_14 / T_w = {:.3f}, T / T_w = {:.3f} at n = 33 (the paper's T_w, T "
                  "are n -> infinity limits: see fig9_Tw, fig9_T)",
                  brk ? r.impact_times[brk - 1] / T_w : 0.0, r.contact_time / T_w));

  ctx.out.figures["fig08"] = {{"chain", c.name},
                              {"trajectory", trajectory_json(trajectory.trajectory())},
                              {"impact_times", r.impact_times},
                              {"interface", (33 - 1) / 2}};
  std::vector<double> dt_star;
  for (double d : dt) dt_star.push_back(d / std::sqrt(1.0 / k_w));
  ctx.out.figures["fig09"] = {{"chain", c.name},    {"dt", dt},   {"v", r.impact_speeds},
                              {"dt_star", dt_star}, {"T_w", T_w}, {"break_p", brk}};
  ctx.out.figures["fig10"] = {
      {"chain", c.name}, {"energies", energies.energies()}, {"total_energy", 0.5 * 33.0}};

  auto column = [&](std::size_t j) { return mode_column(energies, j); };
  const std::vector<double> e2 = column(1);
  const double e2_peak = *std::max_element(e2.begin(), e2.end());
  ctx.claims.add("fig10_E2", "IV, Fig. 10",
                 "E_2 does not complete one oscillation, not even approximately",
                 "E_2^(f) far from 0", json{{"end_over_peak", e2.back() / e2_peak}},
                 verdict(e2.back() / e2_peak > 0.1), "E_2^(f) / max_p E_2^(p) above 0.1", cmd);
  for (std::size_t j = 3; j <= 4; ++j) {
    const int humps = count_local_maxima(column(j - 1));
    ctx.claims.add(fmt::format("fig10_E{}", j), "IV, Fig. 10",
                   fmt::format("E_{} almost makes {} oscillations", j, j - 1),
                   json{{"oscillations", j - 1}}, json{{"oscillations", humps}},
                   verdict(humps == static_cast<int>(j - 1)),
                   "interior maxima of E_j^(p), p = 0..f, equal j - 1", cmd);
  }
  const auto& E = final_modes.energies();
  const auto& w = final_modes.omega();
  double lost = 0, next = 0;
  for (std::size_t j = 1; j < E.size(); ++j) {
    lost += E[j];
    if (j >= 2) next = std::max(next, E[j]);
  }
  ctx.claims.add("fig11_E2", "IV, Figs. 10-11", "E_2 holds most of the trapped energy", "most",
                 json{{"share", E[1] / lost}, {"E2_over_next", E[1] / next}},
                 verdict(E[1] / lost > 0.5), "E_2^(f) / sum_{j>=2} E_j^(f) above 1/2", cmd,
                 fmt::format("1 - eta = {}", g6(r.inelasticity)));
  ctx.out.figures["fig11"] = {{"chain", c.name},
                              {"omega", std::vector<double>(w.begin() + 1, w.end())},
                              {"energy", std::vector<double>(E.begin() + 1, E.end())},
                              {"threshold", 0.001}};

  // T_w and T = 1.5 T_w are claims for a soft cushion and n -> infinity.
  const std::size_t n_big = ctx.settings.quick ? 1001 : 10001;
  const double soft = 0.01;
  const Chain big = cushioned(n_big, soft);
  const HardWallResult rb = hard(big);
  const double Tw_big = static_cast<double>(n_big) / std::sqrt(big.springs.front());
  const std::size_t brk_big = plateau_break(intervals(rb));
  const double t_break = brk_big ? rb.impact_times[brk_big - 1] / Tw_big : 0.0;
  const std::string big_cmd = fmt::format(
      "build/restitution hard --preset cushioned --n {} --ratio 0.01 --record impacts", n_big);
  ctx.claims.add("fig9_Tw", "IV", "the homogeneous-like phase lasts T_w = n sqrt(m/k_w)", 1.0,
                 t_break, verdict(std::abs(t_break - 1) <= 0.1),
                 fmt::format("t at the plateau break / T_w, n = {}, k_w/k_s = 0.01; agrees within "
                             "10%",
                             n_big),
                 big_cmd);
  const double T_ratio = rb.contact_time / Tw_big;
  ctx.claims.add(
      "fig9_T", "IV", "total contact time T = (3n/2) sqrt(m/k_w) = 1.5 T_w", 1.5, T_ratio,
      verdict(std::abs(T_ratio / 1.5 - 1) <= 0.1),
      fmt::format("T / T_w at n = {}, k_w/k_s = 0.01; agrees within 10%", n_big), big_cmd,
      fmt::format("n = 33, k_w/k_s = 0.2: T / T_w = {:.3f}. Measured T / T_w stays near 2 "
                  "from n = 10^3 to 10^4 and k_w/k_s = 0.2 to 0.01 (README, Reproducing "
                  "the paper)",
                  r.contact_time / T_w));
}

// Sec. V: soft walls.

}  // namespace restitution::reproduction
