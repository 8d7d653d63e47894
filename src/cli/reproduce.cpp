#include "reproduce.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <numeric>
#include <string>
#include <vector>

#include "restitution/chain.hpp"
#include "restitution/hard_wall.hpp"
#include "restitution/md.hpp"
#include "restitution/observers.hpp"
#include "restitution/perturbation.hpp"
#include "restitution/soft_wall.hpp"
#include "restitution/spectrum.hpp"
#include "restitution/stats.hpp"

namespace restitution::cli {
namespace {

using json = nlohmann::json;
constexpr double pi = std::numbers::pi;

// ---- small statistics (median and the power-law fit: restitution/stats.hpp) ----

std::vector<double> ranks(const std::vector<double>& v) {
  std::vector<std::size_t> order(v.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return v[a] < v[b]; });
  std::vector<double> r(v.size());
  for (std::size_t i = 0; i < order.size(); ++i) r[order[i]] = static_cast<double>(i);
  return r;
}

double spearman(const std::vector<double>& x, const std::vector<double>& y) {
  const std::vector<double> rx = ranks(x), ry = ranks(y);
  const double mean = 0.5 * static_cast<double>(x.size() - 1);
  double sxy = 0, sxx = 0, syy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (rx[i] - mean) * (ry[i] - mean);
    sxx += (rx[i] - mean) * (rx[i] - mean);
    syy += (ry[i] - mean) * (ry[i] - mean);
  }
  return sxy / std::sqrt(sxx * syy);
}

// Interior local maxima of a sampled curve: its number of humps ("oscillations from 0 and back").
int local_maxima(const std::vector<double>& v) {
  int count = 0;
  for (std::size_t i = 1; i + 1 < v.size(); ++i) count += v[i] > v[i - 1] && v[i] >= v[i + 1];
  return count;
}

std::vector<double> log_space(double from, double to, std::size_t count) {
  std::vector<double> v(count);
  for (std::size_t i = 0; i < count; ++i) {
    const double s = count > 1 ? static_cast<double>(i) / static_cast<double>(count - 1) : 0.0;
    v[i] = from * std::pow(to / from, s);
  }
  return v;
}

std::vector<std::size_t> log_sizes(std::size_t from, std::size_t to, std::size_t count) {
  std::vector<std::size_t> sizes;
  for (double x : log_space(static_cast<double>(from), static_cast<double>(to), count)) {
    const auto n = static_cast<std::size_t>(std::llround(x));
    if (sizes.empty() || sizes.back() != n) sizes.push_back(n);
  }
  return sizes;
}

std::string g6(double x) { return fmt::format("{:.6g}", x); }

// ---- the runs ----

HardWallResult hard(const Chain& chain) { return run_hard_wall<double>(chain, spectrum(chain)); }

std::vector<double> intervals(const HardWallResult& r) {  // dt_p = t_{p+1} - t_p, p = 1..f-1
  std::vector<double> dt;
  for (std::size_t p = 1; p < r.impact_times.size(); ++p)
    dt.push_back(r.impact_times[p] - r.impact_times[p - 1]);
  return dt;
}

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

// The phases cos(omega'_j t_half) make the soft-wall inelasticity at one zeta erratic; the
// claims compare averages over a short window [zeta, 1.5 zeta).
template <class F>
double window_average(double zeta, int samples, F&& value) {
  double sum = 0;
  for (int i = 0; i < samples; ++i) sum += value(zeta * (1.0 + 0.5 * i / samples));
  return sum / samples;
}

double one_sided_inelasticity(const Chain& c, const Spectrum& free, double zeta) {
  SoftWallOptions o;
  o.zeta = zeta;
  return run_soft_wall(c, free, o).inelasticity;
}

std::vector<std::size_t> all_modes(const Chain& c) {  // 0-based, c.m. mode first
  std::vector<std::size_t> modes(c.size());
  std::iota(modes.begin(), modes.end(), std::size_t{0});
  return modes;
}

// E_j^(p), p = 0..f, of recorded mode column j.
std::vector<double> mode_column(const ModeEnergyRecorder& rec, std::size_t j) {
  std::vector<double> v;
  for (const auto& row : rec.energies()) v.push_back(row[j]);
  return v;
}

json trajectory_json(const Trajectory& t) {
  return {{"t", t.times}, {"x", t.positions}};
}

// ---- the claims table ----

class Claims {
 public:
  explicit Claims(json& rows) : rows_(rows) {}
  void add(const std::string& id, const std::string& section, const std::string& claim,
           json paper, json measured, const std::string& status, const std::string& rule,
           const std::string& command, const std::string& note = "") {
    rows_.push_back({{"id", id},
                     {"section", section},
                     {"claim", claim},
                     {"paper", std::move(paper)},
                     {"measured", std::move(measured)},
                     {"status", status},
                     {"rule", rule},
                     {"command", command},
                     {"note", note}});
  }

 private:
  json& rows_;
};

const char* verdict(bool ok) { return ok ? "agrees" : "disagrees"; }

constexpr const char* reproduce_command = "build/restitution reproduce";

struct Context {
  const ReproduceSettings& settings;
  Reproduction& out;
  Claims claims;
  double lambda = 0, kappa = 0;  // the homogeneous plateau at the largest n, for Fig. 3's lines
};

// ---- stages ----

// Fig. 1, Eq. 16 and the homogeneous plateau (Sec. III).
void homogeneous_stage(Context& ctx) {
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
  const double integral =
      std::pow(3.0, -4.0 / 3.0) * (-std::tgamma(-mu) * std::cos(pi * mu / 2) * std::pow(2.0, mu - 1));
  const double A_closed = 4.0 / pi * integral;  // lambda / kappa = 2
  ctx.claims.add("eq16_closed_form", "III, Eq. 16",
                 "A = (16 kappa^2 / (pi lambda^2)) int_0^inf sin^2(u^3/3)/u^2 du with lambda/kappa "
                 "= 2",
                 0.6522, A_closed, verdict(std::abs(A_closed - 0.6522) <= 1e-4),
                 "the integral in closed form (Gamma functions); agrees within 1e-4",
                 reproduce_command,
                 fmt::format("integral = {:.6f}; with the measured lambda, kappa at n = {}: A = {}",
                             integral, n_big,
                             g6(16 * big.kappa * big.kappa / (pi * big.lambda * big.lambda) *
                                integral)));
  const double A_measured = big.inelasticity * std::pow(nn, 2.0 / 3.0);
  // The approach to the limit: (1 - eta) n^(2/3) on the way to the largest n.
  std::string trend;
  for (std::size_t n : {1000u, 10000u, 30000u}) {
    if (n >= n_big) break;
    const double x = hard(homogeneous(n)).inelasticity * std::pow(static_cast<double>(n), 2.0 / 3.0);
    trend += fmt::format("{} at n = {}, ", g6(x), n);
  }
  ctx.claims.add("eq16_measured", "III, Eq. 16",
                 fmt::format("A = (1 - eta) n^(2/3) at the largest n ({})", n_big), 0.6522,
                 A_measured, verdict(std::abs(A_measured / 0.6522 - 1) <= 0.05),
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
                 fmt::format("f / n at n = {}; agrees within 5e-4", n_big), big_cmd + "  (collisions)");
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
                 pi / std::sqrt(2.0), dt2, verdict(std::abs(dt2 / (pi / std::sqrt(2.0)) - 1) <= 1e-9),
                 "t_2 - t_1 of the n = 2, k = 1 chain; agrees within 1e-9 relative",
                 "build/restitution hard --n 2 --record impacts --out out/n2",
                 fmt::format("f = {} impacts", two.collisions));

  json fig;
  fig["n"] = ns;
  fig["one_minus_eta"] = loss;
  fig["fit"] = {{"A", fit.A}, {"beta", fit.beta}};
  fig["paper_fit"] = {{"A", 0.75}, {"beta", 0.68}};
  fig["continuation"] = {{"n", ns_cont}, {"one_minus_eta", loss_cont},
                         {"fit", {{"A", fit_cont.A}, {"beta", fit_cont.beta}}}};
  fig["eq16"] = {{"A", A_closed}, {"beta", 2.0 / 3.0}};
  fig["largest"] = {{"n", n_big}, {"one_minus_eta", big.inelasticity}};
  ctx.out.figures["fig01"] = fig;
}

// Figs. 2-4: the n = 9, k = 8 chain.
void nine_stage(Context& ctx) {
  const Chain c = homogeneous(9, 8.0);
  RecorderSet rec;
  rec.mode_energies.emplace(all_modes(c));
  rec.trajectory.emplace(c, 0.01, 0.25);
  const HardWallResult r = run_hard_wall<double>(c, spectrum(c), {}, rec);
  const std::string cmd = "build/restitution hard --n 9 --k 8 --record modes,impacts,trajectory";
  const double unit = std::sqrt(1.0 / 8.0);

  ctx.out.figures["fig02"] = {{"chain", c.name},
                              {"trajectory", trajectory_json(rec.trajectory->trajectory())},
                              {"impact_times", r.impact_times},
                              {"sound_speed", std::sqrt(8.0)}};
  std::vector<double> dt_star;
  for (double dt : intervals(r)) dt_star.push_back(dt / unit);
  // v_p* = v_p / v_c with v_c = 1
  ctx.out.figures["fig03"] = {{"chain", c.name}, {"dt_star", dt_star}, {"v_star", r.impact_speeds},
                              {"lambda", ctx.lambda}, {"kappa", ctx.kappa},
                              {"paper", {{"lambda", 2.2995}, {"kappa", 1.1498}}}};
  ctx.out.figures["fig04"] = {{"chain", c.name}, {"energies", rec.mode_energies->energies()},
                              {"total_energy", 0.5 * 9.0}};
  auto column = [&](std::size_t j) { return mode_column(*rec.mode_energies, j); };
  const std::vector<double> e2 = column(1);
  const auto peak = static_cast<std::size_t>(std::max_element(e2.begin(), e2.end()) - e2.begin());
  ctx.claims.add("fig4_exchange", "III, Fig. 4a",
                 "E_2 takes the c.m. energy for 0 <= p <= 4 and gives it back for 4 <= p <= 8 "
                 "(f = 8)",
                 json{{"peak_p", 4}, {"f", 8}},
                 json{{"peak_p", peak}, {"f", r.collisions}},
                 verdict(peak == 4 && r.collisions == 8), "the p of max E_2^(p) and f, exactly",
                 cmd);
  for (std::size_t j = 2; j <= 4; ++j) {
    const std::vector<double> e = column(j - 1);
    const int humps = local_maxima(e);
    const double peak_e = *std::max_element(e.begin(), e.end());
    const double end_share = e.back() / peak_e;
    ctx.claims.add(fmt::format("fig4_E{}", j), "III, Fig. 4",
                   fmt::format("E_{} almost makes {} oscillation(s) from 0 and back", j, j - 1),
                   json{{"oscillations", j - 1}},
                   json{{"oscillations", humps}, {"end_over_peak", end_share}},
                   verdict(humps == static_cast<int>(j - 1) && end_share < 0.1),
                   "interior maxima of E_j^(p), p = 0..f, equal j - 1 and E_j^(f) < 0.1 max_p "
                   "E_j^(p)",
                   cmd, j == 4 ? "the paper: the trend breaks down for larger j, already for j = 4"
                               : "");
  }
}

// Fig. 5: the n = 1001, k = 1000 chain's trapped energy by frequency.
void fig5_stage(Context& ctx) {
  const Chain c = homogeneous(1001, 1000.0);
  RecorderSet rec;
  rec.final_modes.emplace();
  const HardWallResult r = run_hard_wall<double>(c, spectrum(c), {}, rec);
  const auto& E = rec.final_modes->energies();
  const auto& w = rec.final_modes->omega();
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
  ctx.out.figures["fig05"] = {{"chain", c.name}, {"omega", std::vector<double>(w.begin() + 1, w.end())},
                              {"energy", std::vector<double>(E.begin() + 1, E.end())},
                              {"printed_bound", printed}, {"scale", scale}};
}

// Figs. 6 and 7: cushioned chains.
void cushion_sweeps_stage(Context& ctx) {
  const bool quick = ctx.settings.quick;
  std::vector<double> ratios = log_space(0.01, 1.0, quick ? 100 : 400), etas;
  for (double r : ratios) etas.push_back(hard(cushioned(33, r)).eta);
  const double rho = spearman(ratios, etas);
  const double eta_one = etas.back();
  const double eta_min = *std::min_element(etas.begin(), etas.end());
  ctx.claims.add("fig6_trend", "IV, Fig. 6",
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
                 "k_w/k_s = 0.2: the deviation from eta = 1 persists to n = 1000",
                 "persists", json{{"mean_loss_n10_100", small}, {"mean_loss_n500_1000", large}},
                 verdict(large >= 0.5 * small),
                 "mean 1 - eta over n = 500..1000 at least half the mean over n = 10..100",
                 "build/restitution hard --preset cushioned --n N --ratio 0.2 --json");
  ctx.out.figures["fig07"] = {{"n", ns}, {"eta", eta_n}, {"ratio", 0.2}};
}

// Figs. 8-11: the n = 33, k_w/k_s = 0.2 cushioned chain; Fig. 9's times at large n.
void cushion33_stage(Context& ctx) {
  const Chain c = cushioned(33, 0.2);
  RecorderSet rec;
  rec.mode_energies.emplace(all_modes(c));
  rec.final_modes.emplace();
  rec.trajectory.emplace(c, 0.02, 0.25);
  const HardWallResult r = run_hard_wall<double>(c, spectrum(c), {}, rec);
  const std::string cmd =
      "build/restitution hard --preset cushioned --n 33 --ratio 0.2 --record impacts,modes";
  const double k_w = c.springs.front();
  const double T_w = 33.0 / std::sqrt(k_w);
  const std::vector<double> dt = intervals(r);
  const std::size_t brk = plateau_break(dt);

  ctx.claims.add("fig9_impacts", "IV, Fig. 9", "n = 33, k_w/k_s = 0.2: f = 24 impacts", 24,
                 r.collisions, verdict(r.collisions == 24), "exactly", cmd);
  ctx.claims.add("fig9_phases", "IV, Fig. 9",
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
                              {"trajectory", trajectory_json(rec.trajectory->trajectory())},
                              {"impact_times", r.impact_times},
                              {"interface", (33 - 1) / 2}};
  std::vector<double> dt_star;
  for (double d : dt) dt_star.push_back(d / std::sqrt(1.0 / k_w));
  ctx.out.figures["fig09"] = {{"chain", c.name}, {"dt", dt}, {"v", r.impact_speeds},
                              {"dt_star", dt_star}, {"T_w", T_w}, {"break_p", brk}};
  ctx.out.figures["fig10"] = {{"chain", c.name}, {"energies", rec.mode_energies->energies()},
                              {"total_energy", 0.5 * 33.0}};

  auto column = [&](std::size_t j) { return mode_column(*rec.mode_energies, j); };
  const std::vector<double> e2 = column(1);
  const double e2_peak = *std::max_element(e2.begin(), e2.end());
  ctx.claims.add("fig10_E2", "IV, Fig. 10",
                 "E_2 does not complete one oscillation, not even approximately",
                 "E_2^(f) far from 0", json{{"end_over_peak", e2.back() / e2_peak}},
                 verdict(e2.back() / e2_peak > 0.1), "E_2^(f) / max_p E_2^(p) above 0.1", cmd);
  for (std::size_t j = 3; j <= 4; ++j) {
    const int humps = local_maxima(column(j - 1));
    ctx.claims.add(fmt::format("fig10_E{}", j), "IV, Fig. 10",
                   fmt::format("E_{} almost makes {} oscillations", j, j - 1),
                   json{{"oscillations", j - 1}}, json{{"oscillations", humps}},
                   verdict(humps == static_cast<int>(j - 1)),
                   "interior maxima of E_j^(p), p = 0..f, equal j - 1", cmd);
  }
  const auto& E = rec.final_modes->energies();
  const auto& w = rec.final_modes->omega();
  double lost = 0, next = 0;
  for (std::size_t j = 1; j < E.size(); ++j) {
    lost += E[j];
    if (j >= 2) next = std::max(next, E[j]);
  }
  ctx.claims.add("fig11_E2", "IV, Figs. 10-11", "E_2 holds most of the trapped energy",
                 "most", json{{"share", E[1] / lost}, {"E2_over_next", E[1] / next}},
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
  const std::string big_cmd =
      fmt::format("build/restitution hard --preset cushioned --n {} --ratio 0.01 --record impacts",
                  n_big);
  ctx.claims.add("fig9_Tw", "IV", "the homogeneous-like phase lasts T_w = n sqrt(m/k_w)", 1.0,
                 t_break, verdict(std::abs(t_break - 1) <= 0.1),
                 fmt::format("t at the plateau break / T_w, n = {}, k_w/k_s = 0.01; agrees within "
                             "10%",
                             n_big),
                 big_cmd);
  const double T_ratio = rb.contact_time / Tw_big;
  ctx.claims.add("fig9_T", "IV", "total contact time T = (3n/2) sqrt(m/k_w) = 1.5 T_w", 1.5,
                 T_ratio, verdict(std::abs(T_ratio / 1.5 - 1) <= 0.1),
                 fmt::format("T / T_w at n = {}, k_w/k_s = 0.01; agrees within 10%", n_big),
                 big_cmd,
                 fmt::format("n = 33, k_w/k_s = 0.2: T / T_w = {:.3f}. Measured T / T_w stays near 2 "
                             "from n = 10^3 to 10^4 and k_w/k_s = 0.2 to 0.01 (README, Reproducing "
                             "the paper)",
                             r.contact_time / T_w));
}

// Sec. V: soft walls.
void soft_stage(Context& ctx) {
  const bool quick = ctx.settings.quick;
  const Chain c = homogeneous(30, 1.0);
  const Spectrum free = spectrum(c);
  const double eta_hard = hard(c).eta;
  json cross;
  std::vector<double> zetas = log_space(1e-3, 1e4, quick ? 36 : 111), one, well, eq20, eq21;
  for (double z : zetas) {
    one.push_back(1 - one_sided_inelasticity(c, free, z));
    well.push_back(run_harmonic_well(c, free, z).eta);
    eq20.push_back(1 - perturbative_inelasticity(c, free, z));
    eq21.push_back(1 - asymptotic_inelasticity(30, 1.0, z));
  }
  ctx.out.figures["soft_wall_crossover"] = {{"chain", c.name}, {"zeta", zetas},
                                            {"one_sided", one},  {"well", well},
                                            {"eq20", eq20},      {"eq21", eq21},
                                            {"hard", eta_hard},  {"k_over_n", 1.0 / 30}};

  // Eq. 21 against Eq. 20, n -> infinity at zeta << k/n.
  json ratios = json::array();
  double last_ratio = 0;
  for (std::size_t n : {10u, 100u, 1000u, 10000u, 100000u}) {
    if (quick && n > 10000) break;
    const Chain h = homogeneous(n, 1.0);
    const double zeta = 1e-3 / static_cast<double>(n);
    last_ratio = perturbative_inelasticity(h, closed_form_spectrum(h), zeta) /
                 asymptotic_inelasticity(n, 1.0, zeta);
    ratios.push_back({{"n", n}, {"eq20_over_eq21", last_ratio}});
  }
  ctx.claims.add("eq21_vs_eq20", "V, Eq. 21",
                 "Eq. 21 (2 zeta^2 n^2 / (3 pi^4 k^2)) is the n -> infinity form of Eq. 20", 1.0,
                 last_ratio, verdict(std::abs(last_ratio - 1) <= 0.05),
                 "Eq. 20 / Eq. 21 at the largest n, zeta = 10^-3 k/n; agrees within 5%",
                 "build/restitution soft --n N --zeta Z --model well --json  (eta_perturbative, "
                 "eta_asymptotic)",
                 fmt::format("ratio -> pi^4/30 = {:.6f}: Eq. 21 replaces sum_q q^-4 = pi^4/90 "
                             "(dominated by q = 1, 2) with the integral from q = 1, which is 1/3. "
                             "Ratios: {}",
                             std::pow(pi, 4) / 30, ratios.dump()));

  // Eq. 20 against the exact models, averaged over a zeta window (phases).
  const double z0 = 1e-5;
  const int samples = quick ? 40 : 200;
  const double well_ratio = window_average(z0, samples, [&](double z) {
    return run_harmonic_well(c, free, z).inelasticity / perturbative_inelasticity(c, free, z);
  });
  const double wall_ratio = window_average(z0, quick ? 16 : 64, [&](double z) {
    return one_sided_inelasticity(c, free, z) / perturbative_inelasticity(c, free, z);
  });
  ctx.claims.add("eq20_vs_well", "V, Eq. 20",
                 "Eq. 20 gives 1 - eta of the harmonic-well collision (half a period of mode 1)",
                 1.0, well_ratio, verdict(std::abs(well_ratio - 1) <= 0.1),
                 "exact well / Eq. 20, n = 30, averaged over zeta in [1e-5, 1.5e-5); agrees within "
                 "10%",
                 "build/restitution soft --n 30 --zeta 1e-5 --model well --json",
                 "the exact inelasticity is 2 sum_{j>=2} c_j^2 (1 + cos phi_j): the lowest mode of "
                 "K' is not pure c.m. motion, a term Eq. 20 leaves out; twice Eq. 20 on average");
  ctx.claims.add("eq20_vs_one_sided", "V, Eq. 20",
                 "Eq. 20 describes the soft-wall collision (exact one-sided wall)", 1.0,
                 wall_ratio, verdict(std::abs(wall_ratio - 1) <= 0.1),
                 "exact one-sided wall / Eq. 20, n = 30, averaged over zeta in [1e-5, 1.5e-5); "
                 "agrees within 10%",
                 "build/restitution soft --n 30 --zeta 1e-5 --json",
                 "the one-sided wall's single contact is, to first order, the well's half period: "
                 "the same factor ~2 over Eq. 20 (eq20_vs_well)");

  // 1 - eta ~ zeta^2 as zeta -> 0 for every chain (exact one-sided wall).
  json exponents = json::object();
  bool all_two = true;
  for (const Chain& ch : {homogeneous(30, 1.0), cushioned(33, 0.2), random_chain(30, 1)}) {
    const Spectrum fs = spectrum(ch);
    std::vector<double> zs, loss;
    for (double base : {1e-6, 1e-5, 1e-4, 1e-3}) {
      const double z = base / static_cast<double>(ch.size());
      zs.push_back(z);
      loss.push_back(window_average(z, quick ? 16 : 32,
                                    [&](double zz) { return one_sided_inelasticity(ch, fs, zz); }));
    }
    const double p = -fit_power_law(zs, loss).beta;
    exponents[ch.name] = p;
    all_two = all_two && std::abs(p - 2) <= 0.1;
  }
  ctx.claims.add("zeta_squared", "V, Eq. 21",
                 "soft walls are elastic in the adiabatic limit, 1 - eta ~ zeta^2, for every chain",
                 2.0, exponents, verdict(all_two),
                 "fitted exponent of the window-averaged one-sided 1 - eta over zeta = 10^-6..10^-3 "
                 "k/n; agrees within +-0.1 for each chain",
                 "build/restitution soft --preset P --n N --zeta-scan 1e-7:1e-4:31");

  // Inelasticity grows with n at fixed small zeta (Eq. 21: as n^2).
  std::vector<double> ns, loss;
  for (std::size_t n : {10u, 30u, 100u, 300u}) {
    const Chain h = homogeneous(n, 1.0);
    const Spectrum fs = spectrum(h);
    ns.push_back(static_cast<double>(n));
    loss.push_back(window_average(1e-5, quick ? 8 : 16,
                                  [&](double zz) { return one_sided_inelasticity(h, fs, zz); }));
  }
  const double growth = -fit_power_law(ns, loss).beta;
  ctx.claims.add("soft_growth", "V, Eq. 21",
                 "soft-wall inelasticity increases with n (Eq. 21: as n^2)", 2.0, growth,
                 verdict(growth > 0 && std::abs(growth - 2) <= 0.2),
                 "fitted exponent of the one-sided 1 - eta over n = 10..300 at zeta = 1e-5 k; "
                 "agrees if positive and within +-0.2 of 2",
                 "build/restitution soft --n N --zeta 1e-5 --json");
}

// Sec. II: the molecular-dynamics check.
void md_stage(Context& ctx) {
  double worst = 0;
  json drifts = json::object();
  for (const Chain& ch : {homogeneous(100), cushioned(100, 0.2), random_chain(100, 1)}) {
    MdOptions o;
    o.integrator = Integrator::euler_cromer;
    o.energy_every = 1;
    const MdResult r = run_md(ch, o);
    drifts[ch.name] = r.energy_drift;
    worst = std::max(worst, r.energy_drift);
  }
  ctx.claims.add("md_energy", "II",
                 "Euler-Cromer, dt = 0.001 sqrt(m/k): energy constant within 0.05% for n = 100 "
                 "chains",
                 5e-4, drifts, verdict(worst <= 5e-4),
                 "max over the run of |E(t)/E_0 - 1| for homogeneous, cushioned, random n = 100; "
                 "agrees at or below 5e-4",
                 "build/restitution md --n 100 --integrator euler-cromer --json  (energy_drift)",
                 "dt uses the stiffest spring, 0.001 sqrt(m / k_max)");

  using clock = std::chrono::steady_clock;
  auto seconds = [](auto&& f, int repeat) {
    double best = 1e300;
    for (int i = 0; i < repeat; ++i) {
      const auto t0 = clock::now();
      f();
      best = std::min(best, std::chrono::duration<double>(clock::now() - t0).count());
    }
    return best;
  };
  const Chain h = homogeneous(100);
  MdOptions o;
  o.integrator = Integrator::euler_cromer;
  double eta_md = 0, eta_nm = 0;
  const double t_md = seconds([&] { eta_md = run_md(h, o).eta; }, 3);
  const double t_nm = seconds([&] { eta_nm = hard(h).eta; }, 20);
  const double speedup = t_md / t_nm;
  ctx.claims.add("md_speed", "II",
                 "normal modes are about 20x faster than Euler-Cromer MD (and more accurate)", 20.0,
                 speedup, verdict(speedup >= 10 && speedup <= 40),
                 "best-of-repeats time ratio, homogeneous n = 100, one thread of this machine; "
                 "agrees within a factor 2 of 20",
                 "make bench  (Peers table)",
                 fmt::format("MD {:.4f} s, eta error {:.1e}; normal modes {:.5f} s. The ratio grows "
                             "~n (MD steps ~ T / dt ~ n): ~300x at n = 1000 (make bench)",
                             t_md, std::abs(eta_md - eta_nm), t_nm));
}

}  // namespace

Reproduction reproduce(const ReproduceSettings& settings, const ReproduceCheckpoint& checkpoint) {
  Reproduction out;
  Context ctx{settings, out, Claims(out.claims)};
  const std::vector<std::pair<std::string, void (*)(Context&)>> stages = {
      {"homogeneous chains (Fig. 1, Eq. 16)", homogeneous_stage},
      {"n = 9 chain (Figs. 2-4)", nine_stage},
      {"n = 1001 chain (Fig. 5)", fig5_stage},
      {"cushioned sweeps (Figs. 6-7)", cushion_sweeps_stage},
      {"cushioned n = 33 and large n (Figs. 8-11)", cushion33_stage},
      {"soft walls (Sec. V)", soft_stage},
      {"molecular dynamics (Sec. II)", md_stage},
  };
  const int total = static_cast<int>(stages.size());
  for (int i = 0; i < total; ++i) {
    if (settings.progress) settings.progress(stages[i].first, i, total);
    stages[i].second(ctx);
    if (checkpoint) checkpoint(out, i + 1, total);
  }
  if (settings.progress) settings.progress("done", total, total);
  return out;
}

std::string claims_markdown(const nlohmann::json& claims, bool quick, const std::string& partial) {
  auto cell = [](const json& v) {
    std::string s;
    if (v.is_number_float()) {
      s = g6(v.get<double>());
    } else if (v.is_string()) {
      s = v.get<std::string>();
    } else if (v.is_object()) {
      for (const auto& [key, value] : v.items()) {
        if (!s.empty()) s += ", ";
        s += key + " = " + (value.is_number_float() ? g6(value.get<double>()) : value.dump());
      }
    } else {
      s = v.dump();
    }
    std::string escaped;
    for (char ch : s) escaped += ch == '|' ? std::string("\\|") : std::string(1, ch);
    return escaped;
  };
  std::string md = "# The paper's claims, measured again\n\n";
  md += fmt::format(
      "Made by `build/restitution reproduce{}`. Status: *agrees* / *disagrees* by the rule in "
      "each row, fixed before the measurement; *not checkable* where the paper gives nothing to "
      "compare. Units: m = a = v_c = 1.\n\n",
      quick ? " --quick" : "");
  int agree = 0, disagree = 0;
  for (const auto& row : claims) {
    agree += row["status"] == "agrees";
    disagree += row["status"] == "disagrees";
  }
  if (!partial.empty()) md += "**Partial: " + partial + " stages done; the run was stopped or is still going.**\n\n";
  md += fmt::format("{} rows: {} agree, {} disagree.\n\n", claims.size(), agree, disagree);
  md += "| id | section | claim | paper | measured | status | rule | command | note |\n";
  md += "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& row : claims) {
    md += fmt::format("| {} | {} | {} | {} | {} | **{}** | {} | `{}` | {} |\n", cell(row["id"]),
                      cell(row["section"]), cell(row["claim"]), cell(row["paper"]),
                      cell(row["measured"]), cell(row["status"]), cell(row["rule"]),
                      cell(row["command"]), cell(row["note"]));
  }
  return md;
}

}  // namespace restitution::cli
