// The claims of paper Sec. IV: the cushioned chain (Figs. 6-11).
#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "reproduce/claims.hpp"
#include "reproduce/rod_model.hpp"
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
  const double eta_one = etas.back();
  const double eta_min = *std::min_element(etas.begin(), etas.end());
  ctx.claims.add(
      {.id = "fig6_trend",
       .section = "IV, Fig. 6",
       .claim = "n = 33: 'despite some fluctuation, eta generally decreases as the cushion is made "
                "softer and eventually deviates significantly from one'",
       .paper = "decreasing, deviates significantly from 1",
       .measured = {{"spearman_ratio_eta", spearman(ratios, etas)},
                    {"drop", eta_one - eta_min},
                    {"eta_min", eta_min},
                    {"eta_at_1", eta_one}},
       .check = check::all({check::of("spearman_ratio_eta", check::above(0.5)),
                            check::of("drop", check::above(0.1))}),
       .how = "Spearman correlation of eta with k_w/k_s over 0.01..1 ('generally', so above 0.5, "
              "not 1) and eta(1) - min eta ('significantly': above 0.1)",
       .command = "build/restitution hard --preset cushioned --n 33 --ratio R --json"});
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
  ctx.claims.add(
      {.id = "fig7_persists",
       .section = "IV, Fig. 7",
       .claim = "k_w/k_s = 0.2: 'this deviation is not an artifact of the small chain size, but "
                "persists to larger sizes' (n = 10 to 1000)",
       .paper = "persists",
       .measured = {{"mean_loss_n10_100", small},
                    {"mean_loss_n500_1000", large},
                    {"large_over_small", large / small}},
       .check = check::of("large_over_small", check::at_least(0.5)),
       .how = "mean 1 - eta over n = 500..1000 against n = 10..100; 'persists' read as at least "
              "half of it left",
       .command = "build/restitution hard --preset cushioned --n N --ratio 0.2 --json"});
  ctx.out.figures["fig07"] = {{"n", ns}, {"eta", eta_n}, {"ratio", 0.2}};
}

namespace {

// The contact of a hard-wall run in T_w: the end of the main contact (the last impact before
// the longest interval, when that interval is more than 10 plateau intervals, else the last
// impact) and T = t_f - t_1.
struct Contact {
  double main_end = 0, T = 0;
};
Contact contact_in(const HardWallResult& r, double T_w) {
  const std::vector<double> dt = intervals(r);
  Contact c{r.contact_time / T_w, r.contact_time / T_w};
  if (dt.empty()) return c;
  const auto gap = std::max_element(dt.begin(), dt.end());
  if (*gap > 10 * median(dt))
    c.main_end = r.impact_times[static_cast<std::size_t>(gap - dt.begin())] / T_w;
  return c;
}

double weak_time(const Chain& c) {  // T_w = n sqrt(m/k_w)
  return static_cast<double>(c.size()) / std::sqrt(c.springs.front());
}

// Fig. 8's front in the weak half, on a chain long enough to fit a line through it: n = 101,
// k_w/k_s = 0.2 (interface after particle 51), particles 13..38.
void front_in_weak_half(Context& ctx) {
  const Chain c = cushioned(101, 0.2);
  const double k_w = c.springs.front();
  // A twentieth of the time the front takes per site, so each crossing is resolved.
  TrajectoryRecorder path(c, 0.05 / std::sqrt(k_w), 0.25);
  const HardWallResult r = hard(c, {&path});
  const Fronts f = fronts(path.trajectory(), 1.0, median(intervals(r)));
  const std::size_t from = 12, to = 37;  // 0-based
  const double unit = std::sqrt(k_w);    // sites per unit time at a sqrt(k_w/m)
  ctx.claims.add(
      {.id = "fig8_front_weak",
       .section = "IV, Fig. 8",
       .claim = "'a front that propagates up and down the weaker half of the chain, traveling at "
                "the speed of sound in that region, v_sw = a sqrt(k_w/m)'",
       .paper = 1.0,
       .measured = {{"compression_front", front_speed(f.compression, from, to) / unit},
                    {"release_front", front_speed(f.release, from, to) / unit}},
       .check = check::of("compression_front", check::within_relative(1.0, 0.03)),
       .how = "n = 101, k_w/k_s = 0.2: the time each particle is stopped (velocity above -v_c/2), "
              "a straight line through particles 13..38 (inside the weak half, away from the "
              "wall and the interface); its speed in a sqrt(k_w/m), within 3% (the plateau "
              "rule's tolerance). The release front (above +v_c/2) over the same particles is "
              "reported, not judged",
       .command = "build/restitution hard --preset cushioned --n 101 --ratio 0.2 --record "
                  "trajectory"});
}

// The n = 33, k_w/k_s = 0.2 chain's run, as Figs. 8-11's claims read it.
struct Cushion33 {
  const Chain& c;
  const HardWallResult& r;
  std::string cmd, name;
  double k_w, T_w;
  std::vector<double> dt;  // the impacts' intervals
  std::size_t brk;         // the plateau's break (plateau_break)
};

// Fig. 9: the number of impacts, the two phases and each phase against the homogeneous chain.
void fig9_phases(Context& ctx, const Cushion33& run) {
  const HardWallResult& r = run.r;
  const std::string& cmd = run.cmd;
  const std::vector<double>& dt = run.dt;
  const std::size_t brk = run.brk;
  const double k_w = run.k_w, T_w = run.T_w;
  ctx.claims.add({.id = "fig9_impacts",
                  .section = "IV, Fig. 9",
                  .claim = "n = 33, k_w/k_s = 0.2: f = 24 impacts",
                  .paper = 24,
                  .measured = r.collisions,
                  .check = check::equals(24),
                  .how = "exactly",
                  .command = cmd});
  ctx.claims.add(
      {.id = "fig9_phases",
       .section = "IV, Fig. 9",
       .claim = "two phases: homogeneous-like for p = 1 to 13, over-compressed for p = 14 to 24",
       .paper = 14,
       .measured = brk,
       .check = check::equals(14),
       .how = "the first p >= 2 with |dt_p / plateau - 1| > 3% (plateau: median dt_2..dt_f/4)",
       .command = cmd,
       .note = fmt::format("t_14 / T_w = {:.3f}, T / T_w = {:.3f} at n = 33 (the paper's T_w, T "
                           "are n -> infinity limits: see fig9_Tw, fig9_T)",
                           brk ? r.impact_times[brk - 1] / T_w : 0.0, r.contact_time / T_w)});

  // The two phases against each other: the first as a homogeneous chain of k_w, the second
  // "dt_p decreases and v_p increases beyond their homogeneous values".
  std::vector<double> dt_first, v_first, dt_second, v_second;
  for (std::size_t p = 1; p < dt.size(); ++p)  // p: 0-based interval index, impact p + 1
    (p + 1 < brk ? dt_first : dt_second).push_back(dt[p] / std::sqrt(1.0 / k_w));
  for (std::size_t p = 1; p < r.impact_speeds.size(); ++p)
    (p + 1 < brk ? v_first : v_second).push_back(r.impact_speeds[p]);
  const double dt_plateau = median(dt_first), v_plateau = median(v_first);
  ctx.claims.add(
      {.id = "fig9_kw_plateau",
       .section = "IV, Fig. 9",
       .claim = "p = 1 to 13: 'dt_p and v_p exhibit the characteristic plateau behavior of a "
                "homogeneous chain with k = k_w'",
       .paper = {{"dt_star", 2.2995}, {"v", 1.1498}},
       .measured = {{"dt_star", dt_plateau}, {"v", v_plateau}},
       .check = check::all({check::of("dt_star", check::within_relative(2.2995, 0.03)),
                            check::of("v", check::within_relative(1.1498, 0.03))}),
       .how = "medians of dt_p / sqrt(m/k_w) and v_p / v_c over p = 2 to the phase break, "
              "against lambda and kappa; the plateau rule's 3%",
       .command = cmd});
  ctx.claims.add(
      {.id = "fig9_overcompressed",
       .section = "IV, Fig. 9",
       .claim = "p = 14 to 24: 'dt_p decreases and v_p increases beyond their homogeneous values'",
       .paper = "dt below, v above the plateau",
       .measured = {{"dt_over_plateau", median(dt_second) / dt_plateau},
                    {"v_over_plateau", median(v_second) / v_plateau}},
       .check = check::all({check::of("dt_over_plateau", check::below(1.0)),
                            check::of("v_over_plateau", check::above(1.0))}),
       .how = "medians over the over-compressed phase (from the break to the end) against the "
              "first phase's medians",
       .command = cmd});
}

// Figs. 8-10's data: the trajectory and its fronts, the intervals and speeds, the mode energies.
void figs8_to_10_data(Context& ctx, const Cushion33& run, const ModeEnergyRecorder& energies,
                      const TrajectoryRecorder& trajectory) {
  const HardWallResult& r = run.r;
  const std::vector<double>& dt = run.dt;
  const std::string& name = run.name;
  const double k_w = run.k_w, T_w = run.T_w;
  const std::size_t brk = run.brk;
  ctx.out.figures["fig08"] = {
      {"chain", name},
      {"trajectory", trajectory_json(trajectory.trajectory())},
      {"impact_times", r.impact_times},
      {"fronts", fronts_json(fronts(trajectory.trajectory(), 1.0, median(intervals(r))))},
      {"interface", (33 - 1) / 2}};
  std::vector<double> dt_star;
  for (double d : dt) dt_star.push_back(d / std::sqrt(1.0 / k_w));
  ctx.out.figures["fig09"] = {
      {"chain", name}, {"dt", dt},       {"v", r.impact_speeds},           {"dt_star", dt_star},
      {"T_w", T_w},    {"break_p", brk}, {"unit_kw", std::sqrt(1.0 / k_w)}};
  ctx.out.figures["fig10"] = {
      {"chain", name}, {"energies", energies.energies()}, {"total_energy", 0.5 * 33.0}};
}

// Fig. 10: the exchange between the c.m. and mode 2, and the modes' oscillations and growth.
void fig10_modes(Context& ctx, const Cushion33& run, const ModeEnergyRecorder& energies) {
  const std::string& cmd = run.cmd;
  const std::size_t brk = run.brk;
  auto column = [&](std::size_t j) { return mode_column(energies, j); };
  const std::vector<double> e1 = column(0), e2 = column(1);
  const double e2_peak = *std::max_element(e2.begin(), e2.end());
  // "Most of the energy exchange during the interaction occurs between the c.m. mode and the
  // lowest frequency mode": what the c.m. has given up, summed over the impacts, against what
  // mode 2 holds.
  double cm_given = 0, held_by_2 = 0;
  for (std::size_t p = 0; p < e1.size(); ++p) {
    cm_given += e1.front() - e1[p];
    held_by_2 += e2[p];
  }
  ctx.claims.add(
      {.id = "fig10_exchange",
       .section = "IV, Fig. 10",
       .claim = "'most of the energy exchange during the interaction occurs between the c.m. mode "
                "and the lowest frequency mode'",
       .paper = "most (> 1/2)",
       .measured = held_by_2 / cm_given,
       .check = check::above(0.5),
       .how = "sum_p E_2^(p) / sum_p (E_1^(0) - E_1^(p)), p = 0..f",
       .command = cmd});
  ctx.claims.add({.id = "fig10_E2",
                  .section = "IV, Fig. 10",
                  .claim = "'E_2 does not complete one oscillation, not even approximately'",
                  .paper = "E_2^(f) far from 0",
                  .measured = {{"end_over_peak", e2.back() / e2_peak}},
                  .check = check::of("end_over_peak", check::at_least(0.1)),
                  .how = "E_2^(f) / max_p E_2^(p): the converse of the oscillation rule's 10%",
                  .command = cmd});
  json growth = json::object();
  for (std::size_t j = 3; j <= 4; ++j) {
    const std::vector<double> e = column(j - 1);
    ctx.claims.add({.id = fmt::format("fig10_E{}", j),
                    .section = "IV, Fig. 10",
                    .claim = fmt::format("'except for j = 2, E_j almost makes (j - 1) complete "
                                         "oscillations': E_{}, {}",
                                         j, j - 1),
                    .paper = {{"oscillations", j - 1}},
                    .measured = oscillation_measurement(e),
                    .check = oscillation_check(j),
                    .how = oscillation_how,
                    .command = cmd});
    const std::size_t split = std::min(brk ? brk : e.size(), e.size());
    const double first =
        *std::max_element(e.begin(), e.begin() + static_cast<std::ptrdiff_t>(split));
    const double second =
        split < e.size()
            ? *std::max_element(e.begin() + static_cast<std::ptrdiff_t>(split), e.end())
            : 0.0;
    growth[fmt::format("E{}", j)] = second / first;
  }
  ctx.claims.add(
      {.id = "fig10_growth",
       .section = "IV, Fig. 10",
       .claim = "'the amplitude is not constant throughout the interaction, and increases during "
                "the overcompressed phase' (j = 3, 4)",
       .paper = "larger in the over-compressed phase",
       .measured = growth,
       .check = check::each(check::above(1.0)),
       .how = "max_p E_j^(p) after the phase break over max_p before it",
       .command = cmd});
}

// Of the trapped energy E_j^(f), j >= 2: mode 2's share, and mode 2 over the next largest.
std::pair<double, double> trapped_shares(const std::vector<double>& energy) {
  double lost = 0, next = 0;
  for (std::size_t j = 1; j < energy.size(); ++j) {
    lost += energy[j];
    if (j >= 2) next = std::max(next, energy[j]);
  }
  return std::pair{energy[1] / lost, energy[1] / next};
}

// Fig. 11: the energy trapped in mode 2, at n = 33 and over sizes; Fig. 11's data.
void fig11_trapped(Context& ctx, const Cushion33& run, const FinalModeRecorder& final_modes) {
  const HardWallResult& r = run.r;
  const std::string &cmd = run.cmd, &name = run.name;
  const auto& E = final_modes.energies();
  const auto& w = final_modes.omega();
  const auto [share, over_next] = trapped_shares(E);
  ctx.claims.add(
      {.id = "fig11_E2",
       .section = "IV, Fig. 11",
       .claim =
           "'E_2^(f) is orders of magnitude larger than the energy trapped in the other modes'",
       .paper = "orders of magnitude (>= 100x)",
       .measured = {{"E2_over_next", over_next}, {"share", share}},
       .check = check::of("E2_over_next", check::at_least(100)),
       .how = "E_2^(f) over the largest other E_j^(f), j >= 3; 'orders of magnitude' (plural) "
              "read as at least two, a factor 100",
       .command = cmd,
       .note = fmt::format("E_2 holds {:.0f}% of the trapped energy; 1 - eta = {}", 100 * share,
                           g6(r.inelasticity))});
  json size_shares = json::object();
  for (std::size_t n : {33u, 65u, 129u, 257u, 513u, 1001u}) {
    FinalModeRecorder fm;
    hard(cushioned(n, 0.2), {&fm});
    size_shares[fmt::format("n={}", n)] = trapped_shares(fm.energies()).first;
  }
  ctx.claims.add(
      {.id = "fig11_all_sizes",
       .section = "IV",
       .claim = "E_2 'is responsible for most of the lost energy for all sizes of cushioned "
                "chains with k_w/k_s sufficiently small' (k_w/k_s = 0.2, the paper's chain)",
       .paper = "most (> 1/2) at every n",
       .measured = size_shares,
       .check = check::each(check::above(0.5)),
       .how = "E_2^(f) / sum_{j>=2} E_j^(f) at n = 33, 65, 129, 257, 513, 1001",
       .command = "build/restitution hard --preset cushioned --n N --ratio 0.2 --record modes"});
  ctx.out.figures["fig11"] = {{"chain", name},
                              {"omega", std::vector<double>(w.begin() + 1, w.end())},
                              {"energy", std::vector<double>(E.begin() + 1, E.end())},
                              {"threshold", 0.001}};
}

// The engine over n and k_w/k_s, for the continuum model's claims.
struct RodScan {
  std::size_t n_big = 0;       // the largest n
  json rods = json::object();  // T against the rods' at n_big, by ratio
  std::string by_n;            // every run's T and main contact, in words
  Contact soft{};              // the softest cushion (k_w/k_s = 0.01) at n_big
  double Tw_soft = 0;
  std::size_t brk_soft = 0;
  HardWallResult rb;                       // its run
  std::map<std::size_t, double> eta_by_n;  // k_w/k_s = 0.2
};

// T_w and T = 1.5 T_w are claims for a soft cushion and n -> infinity; the continuum model
// (rod_model.hpp) says what the limit is, and is checked against the engine over n and ratio.
RodScan rod_scan(bool quick) {
  RodScan scan;
  scan.n_big = quick ? 1001 : 10001;
  const std::size_t n_big = scan.n_big;
  const std::vector<double> scan_ratios{0.2, 0.05, 0.02, 0.01};
  json& rods = scan.rods;
  std::string& by_n = scan.by_n;
  Contact& soft = scan.soft;
  double& Tw_soft = scan.Tw_soft;
  std::size_t& brk_soft = scan.brk_soft;
  HardWallResult& rb = scan.rb;
  std::map<std::size_t, double>& eta_by_n = scan.eta_by_n;
  for (std::size_t n :
       quick ? std::vector<std::size_t>{1001} : std::vector<std::size_t>{1001, 10001}) {
    for (double ratio : scan_ratios) {
      const Chain ch = cushioned(n, ratio);
      const HardWallResult run = hard(ch);
      const double tw = weak_time(ch);
      const Contact got = contact_in(run, tw);
      const RodContact model = cushion_rods(ratio);
      if (ratio == 0.2) eta_by_n[n] = run.eta;
      by_n +=
          fmt::format("{}n = {}, {}: T = {:.3f} T_w (rods {:.3f}), main contact {:.3f}",
                      by_n.empty() ? "" : "; ", n, ratio, got.T, model.contact_time, got.main_end);
      if (n != n_big) continue;
      rods[fmt::format("ratio={}", ratio)] = {
          {"engine", got.T},
          {"rods", model.contact_time},
          {"relative", std::abs(got.T / model.contact_time - 1)}};
      if (ratio == 0.01)
        soft = got, Tw_soft = tw, brk_soft = plateau_break(intervals(run)), rb = run;
    }
  }
  return scan;
}

// eta in the continuum limit: the rods' rebound, against the engine at two sizes.
void cushion_eta_limit(Context& ctx, RodScan& scan) {
  std::map<std::size_t, double>& eta_by_n = scan.eta_by_n;
  for (std::size_t n : {1001u, 10001u})
    if (!eta_by_n.count(n)) eta_by_n[n] = hard(cushioned(n, 0.2)).eta;
  const double eta_rods = cushion_rods(0.2).eta;
  ctx.claims.add(
      {.id = "cushion_eta_limit",
       .section = "abstract, IV",
       .claim = "for the cushioned chain 'eta remains significantly less than one even in the "
                "thermodynamic limit' (k_w/k_s = 0.2)",
       .paper = "significantly below 1",
       .measured = {{"eta_rods", eta_rods},
                    {"eta_engine_n1001", eta_by_n[1001]},
                    {"eta_engine_n10001", eta_by_n[10001]},
                    {"one_minus_eta_rods", 1 - eta_rods},
                    {"engine_minus_rods", std::abs(eta_by_n[10001] - eta_rods)}},
       .check = check::all({check::of("one_minus_eta_rods", check::at_least(0.1)),
                            check::of("engine_minus_rods", check::at_most(0.05))}),
       .how = "the limit n -> infinity as two St Venant rods of equal mass (rod_model.hpp): "
              "eta = (J / (M v_c) - 1)^2 from the wall's impulse J; 'significantly' read as "
              "1 - eta >= 0.1 (as fig6_trend), and the engine at n = 10001 within 0.05 of it so "
              "that the limit is the chain's",
       .command = "build/restitution hard --preset cushioned --n N --ratio 0.2 --json  (N = "
                  "1001, 10001)",
       .note =
           fmt::format("|eta_engine - eta_rods| = {:.3g} at n = 1001, {:.3g} at n = 10001",
                       std::abs(eta_by_n[1001] - eta_rods), std::abs(eta_by_n[10001] - eta_rods))});
}

// Fig. 9's T_w and T in the limit, and the continuum model's contact times, at the largest n.
void fig9_limits(Context& ctx, const RodScan& scan) {
  const std::size_t n_big = scan.n_big, brk_soft = scan.brk_soft;
  const HardWallResult& rb = scan.rb;
  const double Tw_soft = scan.Tw_soft;
  const Contact& soft = scan.soft;
  const json& rods = scan.rods;
  const std::string& by_n = scan.by_n;
  const double t_break = brk_soft ? rb.impact_times[brk_soft - 1] / Tw_soft : 0.0;
  const std::string big_cmd = fmt::format(
      "build/restitution hard --preset cushioned --n {} --ratio 0.01 --record impacts", n_big);
  ctx.claims.add(
      {.id = "fig9_Tw",
       .section = "IV",
       .claim = "'for any cushioned chain with sufficiently small k_w/k_s, this phase lasts a time "
                "T_w = n sqrt(m/k_w), as n -> infinity'",
       .paper = 1.0,
       .measured = t_break,
       .check = check::within(1.0, 0.1),
       .how = fmt::format("t at the plateau break / T_w, n = {}, k_w/k_s = 0.01; 10% for a limit "
                          "approached at finite n",
                          n_big),
       .command = big_cmd});
  ctx.claims.add(
      {.id = "fig9_T",
       .section = "IV",
       .claim = "'the total interaction time is T = (3n/2) sqrt(m/k_w)' = 1.5 T_w 'for a "
                "sufficiently soft cushion and large chain'",
       .paper = 1.5,
       .measured = soft.T,
       .check = check::within_relative(1.5, 0.1),
       .how = fmt::format("T / T_w at n = {}, k_w/k_s = 0.01; 10% as for T_w", n_big),
       .command = big_cmd,
       .note = fmt::format(
           "the over-compressed phase is not T_w/2 long: with the stiff half rigid it decelerates "
           "with time constant T_w/2, and the main contact ends at (1 + ln 4 / 2) T_w = {:.4f} T_w "
           "(measured {:.3f}); a re-contact follows (fig9_T_rods, README). Measured: {}",
           rigid_main_contact_end, soft.main_end, by_n)});
  ctx.claims.add(
      {.id = "fig9_main_contact",
       .section = "IV (derived here)",
       .claim = "continuum limit, stiff half rigid: the main contact ends at (1 + ln 4 / 2) T_w",
       .paper = "(not in the paper)",
       .measured = soft.main_end,
       .check = check::within_relative(rigid_main_contact_end, 0.02),
       .how = fmt::format("the last impact before the longest interval, in T_w, at n = {}, "
                          "k_w/k_s = 0.01; 2% for finite n and ratio",
                          n_big),
       .command = big_cmd,
       .derived = true});
  ctx.claims.add(
      {.id = "fig9_T_rods",
       .section = "IV (derived here)",
       .claim = "continuum limit, both halves elastic rods: T / T_w for any k_w/k_s",
       .paper = "(not in the paper)",
       .measured = rods,
       .check = check::each(check::of("relative", check::at_most(0.02))),
       .how = fmt::format("|T_engine / T_rods - 1| at n = {} for k_w/k_s = 0.2, 0.05, 0.02, "
                          "0.01; 2% for finite n",
                          n_big),
       .command = "build/restitution hard --preset cushioned --n N --ratio R --json",
       .derived = true});
}

}  // namespace

// Figs. 8-11: the n = 33, k_w/k_s = 0.2 cushioned chain; Fig. 9's times at large n, in this
// order (the claims table keeps it).
void section4_cushion33(Context& ctx) {
  const bool quick = ctx.settings.quick;
  front_in_weak_half(ctx);
  const Chain c = cushioned(33, 0.2);
  ModeEnergyRecorder energies(all_modes(c));
  FinalModeRecorder final_modes;
  TrajectoryRecorder trajectory(c, 0.02, 0.25);
  const HardWallResult r = hard(c, {&energies, &final_modes, &trajectory});
  const std::vector<double> dt = intervals(r);
  const Cushion33 run{
      .c = c,
      .r = r,
      .cmd = "build/restitution hard --preset cushioned --n 33 --ratio 0.2 --record impacts,modes",
      .name = "cushioned chain, n = 33, k_w/k_s = 0.2",
      .k_w = c.springs.front(),
      .T_w = weak_time(c),
      .dt = dt,
      .brk = plateau_break(dt)};
  fig9_phases(ctx, run);
  figs8_to_10_data(ctx, run, energies, trajectory);
  fig10_modes(ctx, run, energies);
  fig11_trapped(ctx, run, final_modes);
  RodScan scan = rod_scan(quick);
  cushion_eta_limit(ctx, scan);
  fig9_limits(ctx, scan);
}

}  // namespace restitution::reproduction
