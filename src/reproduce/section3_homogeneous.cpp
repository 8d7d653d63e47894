// The claims of paper Sec. III: the homogeneous chain (Figs. 1-5, Eqs. 14-16).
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

// Fig. 1, Eq. 16 and the homogeneous plateau (Sec. III).
void section3_homogeneous(Context& ctx) {
  const bool quick = ctx.settings.quick;
  std::vector<double> ns, loss;
  for (std::size_t n = 3; n <= 50; ++n) {
    ns.push_back(static_cast<double>(n));
    loss.push_back(hard(homogeneous(n)).inelasticity);
  }
  const PowerLaw fit = fit_power_law(ns, loss);
  const std::size_t n_cont = quick ? 2000 : 10000;
  std::vector<double> ns_cont, loss_cont;
  for (std::size_t n : log_sizes(50, n_cont, quick ? 12 : 20)) {
    ns_cont.push_back(static_cast<double>(n));
    loss_cont.push_back(hard(homogeneous(n)).inelasticity);
  }
  const PowerLaw fit_cont = fit_power_law(ns_cont, loss_cont);
  const std::string sweep = "build/restitution hard --n N --json  (N = 3..50; inelasticity)";
  // How far the paper's curve and our fit are from the measured points.
  auto max_deviation = [&](double A, double beta) {
    double worst = 0;
    for (std::size_t i = 0; i < ns.size(); ++i)
      worst = std::max(worst, std::abs(A * std::pow(ns[i], -beta) / loss[i] - 1));
    return worst;
  };
  const std::string fit_note = fmt::format(
      "1 - eta = {} at n = 3, {} at n = 50 (0.75 n^-0.68 gives {}, {}). Largest deviation from "
      "the points over n = 3..50: paper's curve {:.0f}%, our fit {:.0f}% (the oscillation the "
      "paper mentions). The paper does not say how it fitted.",
      g6(loss.front()), g6(loss.back()), g6(0.75 * std::pow(3.0, -0.68)),
      g6(0.75 * std::pow(50.0, -0.68)), 100 * max_deviation(0.75, 0.68),
      100 * max_deviation(fit.A, fit.beta));
  ctx.claims.add("fig1_A", "III, Fig. 1", "1 - eta = A n^-beta over n = 3..50: amplitude A", 0.75,
                 fit.A, verdict(std::abs(fit.A / 0.75 - 1) <= 0.03),
                 "least-squares fit of log(1 - eta) on log n; agrees within 3% of 0.75", sweep,
                 fit_note);
  ctx.claims.add("fig1_beta", "III, Fig. 1", "1 - eta = A n^-beta over n = 3..50: exponent beta",
                 0.68, fit.beta, verdict(std::abs(fit.beta / 0.68 - 1) <= 0.03),
                 "same fit; agrees within 3% of 0.68", sweep, fit_note);
  ctx.claims.add(
      "fig1_continuation", "III, Fig. 1",
      fmt::format("the same trend continues to n = 10^4: beta fitted over n = 50..{}", n_cont),
      0.68, fit_cont.beta, verdict(std::abs(fit_cont.beta - 0.68) <= 0.03),
      "fit over the continuation; agrees within +-0.03 of 0.68",
      "build/restitution hard --n N --json  (N log-spaced)",
      fmt::format("A = {} over the continuation; Eq. 16 predicts beta -> 2/3", g6(fit_cont.A)));

  // The largest n: Eq. 16's constant from the numerics and the plateau values.
  const std::size_t n_big = quick ? 10000 : 100000;
  const HardWallResult big = hard(homogeneous(n_big));
  const double nn = static_cast<double>(n_big);
  ctx.lambda = big.lambda;
  ctx.kappa = big.kappa;
  const std::string big_cmd = fmt::format("build/restitution hard --n {} --json", n_big);
  // Eq. 16: 1 - eta ~ n^-2/3 (16 kappa^2 / (pi lambda^2)) I, I = int_0^inf sin^2(u^3/3) / u^2 du.
  // With s = u^3/3: I = 3^(-4/3) int_0^inf s^(-4/3) sin^2 s ds, and for 0 < mu < 2
  // int_0^inf s^(-mu-1) sin^2 s ds = -Gamma(-mu) cos(pi mu / 2) 2^(mu-1) (here mu = 1/3), so
  // I = 0.512226 (checked against quadrature in tests/cli/test_reproduce.py).
  const double mu = 1.0 / 3.0;
  const double integral = std::pow(3.0, -4.0 / 3.0) *
                          (-std::tgamma(-mu) * std::cos(pi * mu / 2) * std::pow(2.0, mu - 1));
  const double A_closed = 4.0 / pi * integral;  // lambda / kappa = 2
  ctx.claims.add(
      "eq16_closed_form", "III, Eq. 16",
      "A = (16 kappa^2 / (pi lambda^2)) int_0^inf sin^2(u^3/3)/u^2 du with lambda/kappa "
      "= 2",
      0.6522, A_closed, verdict(std::abs(A_closed - 0.6522) <= 1e-4),
      "the integral in closed form (Gamma functions); agrees within 1e-4", reproduce_command,
      fmt::format("integral = {:.6f}; with the measured lambda, kappa at n = {}: A = {}", integral,
                  n_big,
                  g6(16 * big.kappa * big.kappa / (pi * big.lambda * big.lambda) * integral)));
  const double A_measured = big.inelasticity * std::pow(nn, 2.0 / 3.0);
  // The approach to the limit: (1 - eta) n^(2/3) on the way to the largest n.
  std::string trend;
  for (std::size_t n : {1000u, 10000u, 30000u}) {
    if (n >= n_big) break;
    const double x =
        hard(homogeneous(n)).inelasticity * std::pow(static_cast<double>(n), 2.0 / 3.0);
    trend += fmt::format("{} at n = {}, ", g6(x), n);
  }
  ctx.claims.add(
      "eq16_measured", "III, Eq. 16",
      fmt::format("A = (1 - eta) n^(2/3) at the largest n ({})", n_big), 0.6522, A_measured,
      verdict(std::abs(A_measured / 0.6522 - 1) <= 0.05),
      "agrees within 5% (Eq. 16 is the n -> infinity limit)", big_cmd,
      fmt::format("(1 - eta) n^(2/3) = {}{} at n = {}: still falling at the largest n, "
                  "through Eq. 16's 0.6522 near n = 5000 (README: Reproducing the paper)",
                  trend, g6(A_measured), n_big));
  ctx.claims.add("lambda", "III", "plateau interval dt_p -> lambda sqrt(m/k) as n -> infinity",
                 2.2995, big.lambda, verdict(std::abs(big.lambda - 2.2995) <= 5e-4),
                 fmt::format("median dt_p / sqrt(m/k) at n = {}; agrees within 5e-4", n_big),
                 big_cmd + "  (lambda)");
  ctx.claims.add("kappa", "III", "plateau speed v_p -> kappa v_c as n -> infinity", 1.1498,
                 big.kappa, verdict(std::abs(big.kappa - 1.1498) <= 5e-4),
                 fmt::format("median v_p / v_c at n = {}; agrees within 5e-4", n_big),
                 big_cmd + "  (kappa)");
  const double f_over_n = static_cast<double>(big.collisions) / nn;
  ctx.claims.add("f_over_n", "III", "impacts f = n / kappa = 0.8697 n", 0.8697, f_over_n,
                 verdict(std::abs(f_over_n - 0.8697) <= 5e-4),
                 fmt::format("f / n at n = {}; agrees within 5e-4", n_big),
                 big_cmd + "  (collisions)");
  const double t_over = big.contact_time / (2 * nn);
  ctx.claims.add("T_over_2n", "III", "contact time T = t_f - t_1 = 2 n sqrt(m/k)", 1.0, t_over,
                 verdict(std::abs(t_over - 1) <= 1e-3),
                 fmt::format("T / (2 n sqrt(m/k)) at n = {}; agrees within 1e-3", n_big),
                 big_cmd + "  (contact_time)");
  const double ratio = big.lambda / big.kappa;
  ctx.claims.add("lambda_over_kappa", "III", "lambda / kappa = 2 (from the impulse)", 2.0, ratio,
                 verdict(std::abs(ratio - 2) <= 1e-3),
                 fmt::format("measured lambda / kappa at n = {}; agrees within 1e-3", n_big),
                 big_cmd);
  const HardWallResult two = hard(homogeneous(2));
  const double dt2 = two.impact_times.size() > 1 ? two.impact_times[1] - two.impact_times[0] : 0;
  ctx.claims.add("n2_interval", "III", "n = 2: dt_1 = pi sqrt(m / 2k) = 2.2214 sqrt(m/k)",
                 pi / std::sqrt(2.0), dt2,
                 verdict(std::abs(dt2 / (pi / std::sqrt(2.0)) - 1) <= 1e-9),
                 "t_2 - t_1 of the n = 2, k = 1 chain; agrees within 1e-9 relative",
                 "build/restitution hard --n 2 --record impacts --out out/n2",
                 fmt::format("f = {} impacts", two.collisions));

  json fig;
  fig["n"] = ns;
  fig["one_minus_eta"] = loss;
  fig["fit"] = {{"A", fit.A}, {"beta", fit.beta}};
  fig["paper_fit"] = {{"A", 0.75}, {"beta", 0.68}};
  fig["continuation"] = {{"n", ns_cont},
                         {"one_minus_eta", loss_cont},
                         {"fit", {{"A", fit_cont.A}, {"beta", fit_cont.beta}}}};
  fig["eq16"] = {{"A", A_closed}, {"beta", 2.0 / 3.0}};
  fig["largest"] = {{"n", n_big}, {"one_minus_eta", big.inelasticity}};
  ctx.out.figures["fig01"] = fig;
}

// Figs. 2-4: the n = 9, k = 8 chain.

void section3_nine(Context& ctx) {
  const Chain c = homogeneous(9, 8.0);
  ModeEnergyRecorder energies(all_modes(c));
  TrajectoryRecorder trajectory(c, 0.01, 0.25);
  ObserverList rec{&energies, &trajectory, run_observer()};
  const HardWallResult r = hard_wall(c, spectrum(c), {}, &rec);
  require_final(r.stop_reason, "hard wall, " + c.name);
  const std::string cmd = "build/restitution hard --n 9 --k 8 --record modes,impacts,trajectory";
  const double unit = std::sqrt(1.0 / 8.0);

  ctx.out.figures["fig02"] = {{"chain", c.name},
                              {"trajectory", trajectory_json(trajectory.trajectory())},
                              {"impact_times", r.impact_times},
                              {"sound_speed", std::sqrt(8.0)}};
  std::vector<double> dt_star;
  for (double dt : intervals(r)) dt_star.push_back(dt / unit);
  // v_p* = v_p / v_c with v_c = 1
  ctx.out.figures["fig03"] = {
      {"chain", c.name},           {"dt_star", dt_star},
      {"v_star", r.impact_speeds}, {"lambda", ctx.lambda},
      {"kappa", ctx.kappa},        {"paper", {{"lambda", 2.2995}, {"kappa", 1.1498}}}};
  ctx.out.figures["fig04"] = {
      {"chain", c.name}, {"energies", energies.energies()}, {"total_energy", 0.5 * 9.0}};
  auto column = [&](std::size_t j) { return mode_column(energies, j); };
  const std::vector<double> e2 = column(1);
  const auto peak = static_cast<std::size_t>(std::max_element(e2.begin(), e2.end()) - e2.begin());
  ctx.claims.add("fig4_exchange", "III, Fig. 4a",
                 "E_2 takes the c.m. energy for 0 <= p <= 4 and gives it back for 4 <= p <= 8 "
                 "(f = 8)",
                 json{{"peak_p", 4}, {"f", 8}}, json{{"peak_p", peak}, {"f", r.collisions}},
                 verdict(peak == 4 && r.collisions == 8), "the p of max E_2^(p) and f, exactly",
                 cmd);
  for (std::size_t j = 2; j <= 4; ++j) {
    const std::vector<double> e = column(j - 1);
    const int humps = count_local_maxima(e);
    const double peak_e = *std::max_element(e.begin(), e.end());
    const double end_share = e.back() / peak_e;
    ctx.claims.add(
        fmt::format("fig4_E{}", j), "III, Fig. 4",
        fmt::format("E_{} almost makes {} oscillation(s) from 0 and back", j, j - 1),
        json{{"oscillations", j - 1}}, json{{"oscillations", humps}, {"end_over_peak", end_share}},
        verdict(humps == static_cast<int>(j - 1) && end_share < 0.1),
        "interior maxima of E_j^(p), p = 0..f, equal j - 1 and E_j^(f) < 0.1 max_p "
        "E_j^(p)",
        cmd, j == 4 ? "the paper: the trend breaks down for larger j, already for j = 4" : "");
  }
}

// Fig. 5: the n = 1001, k = 1000 chain's trapped energy by frequency.

void section3_fig5(Context& ctx) {
  const Chain c = homogeneous(1001, 1000.0);
  FinalModeRecorder final_modes;
  ObserverList rec{&final_modes, run_observer()};
  const HardWallResult r = hard_wall(c, spectrum(c), {}, &rec);
  require_final(r.stop_reason, "hard wall, " + c.name);
  const auto& E = final_modes.energies();
  const auto& w = final_modes.omega();
  const double n = 1001, root_k = std::sqrt(1000.0);
  const double printed = std::cbrt(n) * root_k, scale = root_k / std::cbrt(n);
  double lost = 0, below_printed = 0, below_scale = 0, below_pi_scale = 0;
  for (std::size_t j = 1; j < E.size(); ++j) {
    lost += E[j];
    if (w[j] < printed) below_printed += E[j];
    if (w[j] < scale) below_scale += E[j];
    if (w[j] < pi * scale) below_pi_scale += E[j];
  }
  const std::string cmd = "build/restitution hard --n 1001 --k 1000 --record modes";
  ctx.claims.add("fig5_range", "III, Fig. 5",
                 "most lost energy at omega < n^(1/3) sqrt(k/m) (= 316 for n = 1001, k = 1000)",
                 "most (> 1/2)", below_printed / lost, verdict(below_printed / lost > 0.5),
                 "share of sum_{j>=2} E_j^(f) in modes below the bound; agrees above 1/2", cmd,
                 fmt::format("vacuous as printed: every mode has omega <= 2 sqrt(k/m) = {:.1f} < "
                             "316. See fig5_scale.",
                             2 * root_k));
  // Where the lost energy does sit: the frequencies below which half and 90% of it lie.
  double cumulative = 0, w50 = 0, w90 = 0;
  for (std::size_t j = 1; j < E.size(); ++j) {
    cumulative += E[j];
    if (w50 == 0 && cumulative >= 0.5 * lost) w50 = w[j];
    if (w90 == 0 && cumulative >= 0.9 * lost) w90 = w[j];
  }
  ctx.claims.add(
      "fig5_scale", "III, Fig. 5",
      "the frequency scale of the lost energy (the printed bound cannot test it)",
      "n^(1/3) sqrt(k/m) = 316",
      json{{"omega_50", w50}, {"omega_90", w90}, {"omega_50_over_scale", w50 / scale}},
      "not checkable",
      "omega_50, omega_90: half, 90% of sum_{j>=2} E_j^(f) lies below them; scale = n^(-1/3) "
      "sqrt(k/m)",
      cmd,
      fmt::format("omega_50 = {:.3g} n^(-1/3) sqrt(k/m): Eq. 16's variable u ~ j n^(-2/3) makes "
                  "n^(-1/3) sqrt(k/m) = {:.3g} the natural scale, which the printed n^(1/3) may "
                  "mean; below it lies {:.3f}, below pi times it {:.3f}. 1 - eta = {}",
                  w50 / scale, scale, below_scale / lost, below_pi_scale / lost,
                  g6(r.inelasticity)));
  ctx.out.figures["fig05"] = {{"chain", c.name},
                              {"omega", std::vector<double>(w.begin() + 1, w.end())},
                              {"energy", std::vector<double>(E.begin() + 1, E.end())},
                              {"printed_bound", printed},
                              {"scale", scale}};
}

// Figs. 6 and 7: cushioned chains.

}  // namespace restitution::reproduction
