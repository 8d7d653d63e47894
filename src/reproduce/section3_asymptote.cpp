// Eq. 16's limit (paper Sec. III): A(n) = (1 - eta) n^(2/3) to n = 10^8 from the stored long
// runs, and the leading-order theory of the end phase (asymptote_theory.hpp) against the engine.
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "reproduce/asymptote_theory.hpp"
#include "reproduce/claims.hpp"
#include "restitution/chain.hpp"
#include "restitution/hard_wall.hpp"
#include "restitution/recorders.hpp"
#include "restitution/stats.hpp"

namespace restitution::reproduction {
namespace {

// Least squares of y on the columns `basis` (each a function of n), with standard errors from
// the residuals (none when the points are as many as the parameters).
struct Fit {
  std::vector<double> coefficients, errors;
};
Fit least_squares(const std::vector<double>& n, const std::vector<double>& y,
                  const std::vector<double (*)(double)>& basis) {
  const std::size_t p = basis.size(), m = n.size();
  // Normal equations, solved by Gauss-Jordan on [X^T X | I] (p <= 3: no conditioning issue
  // at these sizes; n^(-1/3) and n^(-2/3) span 0.05..0.3 and are far from collinear).
  std::vector<std::vector<double>> a(p, std::vector<double>(2 * p, 0.0));
  std::vector<double> xty(p, 0.0);
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t r = 0; r < p; ++r) {
      xty[r] += basis[r](n[i]) * y[i];
      for (std::size_t c = 0; c < p; ++c) a[r][c] += basis[r](n[i]) * basis[c](n[i]);
    }
  for (std::size_t r = 0; r < p; ++r) a[r][p + r] = 1;
  for (std::size_t c = 0; c < p; ++c) {
    const double pivot = a[c][c];
    for (double& v : a[c]) v /= pivot;
    for (std::size_t r = 0; r < p; ++r) {
      if (r == c) continue;
      const double f = a[r][c];
      for (std::size_t k = 0; k < 2 * p; ++k) a[r][k] -= f * a[c][k];
    }
  }
  Fit fit;
  for (std::size_t r = 0; r < p; ++r) {
    double b = 0;
    for (std::size_t c = 0; c < p; ++c) b += a[r][p + c] * xty[c];
    fit.coefficients.push_back(b);
  }
  double rss = 0;
  for (std::size_t i = 0; i < m; ++i) {
    double model = 0;
    for (std::size_t r = 0; r < p; ++r) model += fit.coefficients[r] * basis[r](n[i]);
    rss += (y[i] - model) * (y[i] - model);
  }
  const double s2 = m > p ? rss / static_cast<double>(m - p) : 0.0;
  for (std::size_t r = 0; r < p; ++r) fit.errors.push_back(std::sqrt(s2 * a[r][p + r]));
  return fit;
}
double one(double) {
  return 1.0;
}
double third(double n) {
  return std::pow(n, -1.0 / 3.0);
}
double two_thirds(double n) {
  return std::pow(n, -2.0 / 3.0);
}

// X(n) = X_inf + c n^(-1/3) through the engine's sizes: the theory's approach (the start phase
// adds O(n^(-1/3)) to every end-phase quantity).
json approach(const std::vector<double>& n, const std::vector<double>& x, double theory) {
  const Fit f = least_squares(n, x, {one, third});
  json scaled = json::array();
  for (std::size_t i = 0; i < n.size(); ++i) scaled.push_back((x[i] - theory) * std::cbrt(n[i]));
  return {{"n", n},
          {"engine", x},
          {"extrapolated", f.coefficients[0]},
          {"extrapolated_error", f.errors[0]},
          {"theory", theory},
          {"scaled_residual", scaled}};
}

// The engine's end-phase quantities at one size.
struct EngineRun {
  double n = 0, A = 0;
  double low_mode = 0;  // E_2^(f) n^(1/3): the lowest internal mode
  double omega50 = 0;   // omega_50 n^(1/3)
  double tau_last = 0;  // (t_f - 2n) / n^(1/3)
  std::vector<double> profile;
  // Over the impacts with tau in [-2, -0.5]: the largest |v_p v_{p+1} dt_p / (kappa^2 lambda) - 1|
  // (the bounce's action against the plateau's) and the largest |dt_p / lambda - 1|.
  double action_deviation = 0, interval_deviation = 0;
  double height_deviation = 0;  // the same for v_p dt_p / (kappa lambda), the bounce's height
};
constexpr std::array<double, 5> profile_taus = {-2.0, -1.5, -1.0, -0.5, 0.0};
constexpr double profile_window = 0.5;  // the averaging window in tau

// The wall's impulse density, averaged over [tau - w/2, tau + w/2]: the cumulative impulse
// I(t) = sum_{t_p <= t} 2 v_p, drawn through the middle of each step (t_p, I(t_p^-) + v_p),
// differenced across the window. Through the step middles a regular impact train is a straight
// line, so the impacts' discreteness costs O((dt / window)^2), not O(dt / window).
double impulse_density(const HardWallResult& r, double from, double to) {
  const auto& t = r.impact_times;
  const auto& v = r.impact_speeds;
  std::vector<double> mid(t.size());
  double sum = 0;
  for (std::size_t p = 0; p < t.size(); ++p) mid[p] = sum + v[p], sum += 2 * v[p];
  auto cumulative = [&](double s) {
    if (s <= t.front()) return 0.0;
    if (s >= t.back()) return sum;
    const auto hi = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), s) - t.begin());
    const std::size_t lo = hi - 1;
    return mid[lo] + (mid[hi] - mid[lo]) * (s - t[lo]) / (t[hi] - t[lo]);
  };
  return (cumulative(to) - cumulative(from)) / (to - from);
}

EngineRun measure(std::size_t size) {
  FinalModeRecorder final_modes;
  const HardWallResult r = hard(homogeneous(size), {&final_modes});
  EngineRun run;
  run.n = static_cast<double>(size);
  const double scale = std::cbrt(run.n);
  run.A = r.inelasticity * scale * scale;
  const auto& E = final_modes.energies();
  const auto& w = final_modes.omega();
  run.low_mode = E[1] * scale;
  double lost = 0, cumulative = 0;
  for (std::size_t j = 1; j < E.size(); ++j) lost += E[j];
  for (std::size_t j = 1; j < E.size(); ++j) {
    cumulative += E[j];
    if (cumulative >= 0.5 * lost) {
      run.omega50 = w[j] * scale;
      break;
    }
  }
  run.tau_last = (r.impact_times.back() - 2 * run.n) / scale;
  for (std::size_t p = 0; p + 1 < r.impact_times.size(); ++p) {
    const double tau = (r.impact_times[p] - 2 * run.n) / scale;
    if (tau < -2.0 || tau > -0.5) continue;
    const double dt = r.impact_times[p + 1] - r.impact_times[p];
    const double action = r.impact_speeds[p] * r.impact_speeds[p + 1] * dt;
    run.action_deviation =
        std::max(run.action_deviation, std::abs(action / (r.kappa * r.kappa * r.lambda) - 1));
    run.interval_deviation = std::max(run.interval_deviation, std::abs(dt / r.lambda - 1));
    run.height_deviation = std::max(run.height_deviation,
                                    std::abs(r.impact_speeds[p] * dt / (r.kappa * r.lambda) - 1));
  }
  for (double tau : profile_taus) {
    const double lo = 2 * run.n + scale * (tau - profile_window / 2);
    const double hi = 2 * run.n + scale * (tau + profile_window / 2);
    run.profile.push_back(impulse_density(r, lo, hi));
  }
  return run;
}

// Phi averaged over the same window (Simpson, 400 intervals; Phi is smooth there but for its
// kink at tau_0, which the windows end before).
double mean_profile(double tau) {
  const int m = 400;
  const double a = tau - profile_window / 2, h = profile_window / m;
  double s = end_profile(a) + end_profile(a + profile_window);
  for (int i = 1; i < m; ++i) s += (i % 2 ? 4 : 2) * end_profile(a + i * h);
  return s * h / 3 / profile_window;
}

// The stored A(n) (docs/data/eq16_asymptote.json): a size and its A, or, for a dense window (the
// 20 sizes of bench/convolution.py --dense and any other run within 5% of the centre), their
// mean (A oscillates with n) and its standard error. `raw` holds every run as stored.
struct StoredPoint {
  double n = 0, A = 0, spread = 0;  // spread: standard error of a window's mean (0: one run)
  std::size_t runs = 1;
};
std::vector<StoredPoint> stored_points(const std::vector<std::filesystem::path>& dirs,
                                       std::string& source,
                                       std::vector<std::pair<double, double>>& raw) {
  source = "(no stored results found)";
  for (const std::filesystem::path& dir : dirs) {
    std::ifstream in(dir / "eq16_asymptote.json");
    if (!in) continue;
    const json stored = json::parse(in);
    for (const auto& p : stored.at("points"))
      if (p.at("stop_reason") == "receded")
        raw.emplace_back(p.at("n").get<double>(), p.at("A").get<double>());
    source = (dir / "eq16_asymptote.json").string();
    break;
  }
  std::sort(raw.begin(), raw.end());
  std::vector<StoredPoint> points;
  std::vector<bool> used(raw.size(), false);
  for (double centre : {1e5, 1e6}) {
    std::vector<double> window;
    std::vector<std::size_t> members;
    for (std::size_t i = 0; i < raw.size(); ++i)
      if (std::abs(raw[i].first / centre - 1) <= 0.0501)
        window.push_back(raw[i].second), members.push_back(i);
    if (window.size() < 5) continue;
    for (std::size_t i : members) used[i] = true;
    const Summary w = summarize(window);
    points.push_back({centre, w.mean, w.sem, w.count});
  }
  for (std::size_t i = 0; i < raw.size(); ++i)
    if (!used[i]) points.push_back({raw[i].first, raw[i].second, 0.0, 1});
  std::sort(points.begin(), points.end(),
            [](const StoredPoint& x, const StoredPoint& y) { return x.n < y.n; });
  return points;
}

// Eq. 16's integral in closed form (section3_homogeneous.cpp).
double eq16_closed_form_A() {
  const double mu = 1.0 / 3.0;
  return 4.0 / pi * std::pow(3.0, -4.0 / 3.0) *
         (-std::tgamma(-mu) * std::cos(pi * mu / 2) * std::pow(2.0, mu - 1));
}

// The end-phase quadrature with the paper's sharp end gives back Eq. 16's constant.
void eq16_sharp_end(Context& ctx, const AsymptoteTheory& theory, double A_closed) {
  const std::string theory_cmd =
      "build/restitution reproduce  (src/reproduce/asymptote_theory.cpp)";
  ctx.claims.add(
      {.id = "eq16_sharp_end",
       .section = "III, Eq. 16 (derived here)",
       .claim = "the end-phase quadrature with the paper's sharp end B_14(k) = 1 - e^{-ik^3/3} "
                "gives Eq. 16's constant",
       .paper = A_closed,
       .measured = {{"A_sharp", theory.A_sharp}, {"quadrature_error", theory.A_sharp_error}},
       .check = check::of("A_sharp", check::within(A_closed, 1e-6)),
       .how = "(2 / (pi a)) int_0^inf |B_14|^2 / k^2 dk by Gauss-Legendre panels to k = 20 and "
              "the tail's expansion, against the closed form; 1e-6, a thousand times the "
              "quadrature's error estimate",
       .command = theory_cmd,
       .derived = true});
}

// The engine at three sizes (their measurements against the theory's leading order).
std::vector<EngineRun> engine_runs() {
  std::vector<EngineRun> runs;
  for (std::size_t n : {10000u, 100000u, 1000000u}) runs.push_back(measure(n));
  return runs;
}
std::vector<double> sizes_of(const std::vector<EngineRun>& runs) {
  std::vector<double> ns;
  for (const EngineRun& r : runs) ns.push_back(r.n);
  return ns;
}

const std::string engine_cmd =
    "build/restitution hard --n N --record impacts,modes --json  (N = 10^4, 10^5, 10^6)";
constexpr const char* approach_how =
    "X(n) = X_inf + c n^(-1/3) fitted through n = 10^4, 10^5, 10^6 (the start phase adds "
    "O(n^(-1/3))); scaled_residual = (X(n) - theory) n^(1/3) stays bounded if that is the "
    "approach";

// The lowest modes, the median frequency and the last impact against the end-phase theory.
void eq16_end_phase(Context& ctx, const AsymptoteTheory& theory,
                    const std::vector<EngineRun>& runs) {
  const std::vector<double> ns = sizes_of(runs);
  std::vector<double> low, median_w, last;
  for (const EngineRun& r : runs)
    low.push_back(r.low_mode), median_w.push_back(r.omega50), last.push_back(r.tau_last);
  ctx.claims.add({.id = "eq16_low_mode",
                  .section = "III, Eq. 16 (derived here)",
                  .claim = "the lowest modes keep E_q n^(1/3) -> 4 Ai'(x_0)^2 / a^2",
                  .paper = theory.low_mode,
                  .measured = approach(ns, low, theory.low_mode),
                  .check = check::of("extrapolated", check::within_relative(theory.low_mode, 0.05)),
                  .how = std::string("E_2^(f) n^(1/3) (the lowest internal mode, k_q -> 0); ") +
                         approach_how + "; 5%, the leading order's reach at these sizes",
                  .command = engine_cmd,
                  .derived = true});
  ctx.claims.add(
      {.id = "eq16_median_frequency",
       .section = "III, Eq. 16 (derived here)",
       .claim = "half the lost energy lies below omega_50 = a k_50 n^(-1/3) sqrt(k/m)",
       .paper = theory.omega50,
       .measured = approach(ns, median_w, theory.omega50),
       .check = check::of("extrapolated", check::within_relative(theory.omega50, 0.05)),
       .how = std::string("omega_50 n^(1/3): the frequency below which half of sum_{j>=2} "
                          "E_j^(f) lies; ") +
              approach_how + "; 5%",
       .command = engine_cmd,
       .derived = true});
  ctx.claims.add(
      {.id = "eq16_tau0",
       .section = "III, Eq. 16 (derived here)",
       .claim = "the impulses stop at t = 2n + tau_0 n^(1/3), tau_0 = -x_0 / a",
       .paper = theory.tau0,
       .measured = approach(ns, last, theory.tau0),
       .check = check::of("extrapolated", check::within(theory.tau0, 0.05)),
       .how = std::string("the last impact's tau = (t_f - 2n) / n^(1/3); ") + approach_how +
              "; 0.05 in tau, twice the impacts' spacing at 10^6",
       .command = engine_cmd,
       .note = "the last impact's tau moves in steps of lambda / n^(1/3) (0.11 at "
               "10^4), so the extrapolation's own error is of the tolerance's size: "
               "weak evidence either way",
       .derived = true,
       .alternatives = {{"the extrapolation's error within the tolerance too",
                         check::all({check::of("extrapolated", check::within(theory.tau0, 0.05)),
                                     check::of("extrapolated_error", check::at_most(0.05))})}}});
}

// The impulse density near the echo against Phi(tau).
void eq16_end_profile(Context& ctx, const std::vector<EngineRun>& runs) {
  const std::vector<double> ns = sizes_of(runs);
  json by_tau = json::object();
  for (std::size_t k = 0; k < profile_taus.size(); ++k) {
    std::vector<double> x;
    for (const EngineRun& r : runs) x.push_back(r.profile[k]);
    by_tau[fmt::format("tau={:+.1f}", profile_taus[k])] =
        approach(ns, x, mean_profile(profile_taus[k]));
  }
  double worst = 0;
  for (const auto& [key, row] : by_tau.items())
    worst =
        std::max(worst, std::abs(row["extrapolated"].get<double>() - row["theory"].get<double>()));
  ctx.claims.add(
      {.id = "eq16_end_profile",
       .section = "III, Eq. 16 (derived here)",
       .claim = "near the echo the wall's impulse density follows Phi(tau) = 1 - 2 S(a tau), "
                "t = 2n + n^(1/3) tau",
       .paper = "Phi(tau)",
       .measured = {{"largest_deviation", worst}, {"by_tau", by_tau}},
       .check = check::of("largest_deviation", check::at_most(0.05)),
       .how = std::string("the impulse density averaged over tau +- 0.25 (the cumulative "
                          "impulse through the steps' middles, differenced) at tau = -2, "
                          "-1.5, -1, -0.5, 0, against Phi averaged alike; ") +
              approach_how + "; largest |extrapolated - Phi| at most 0.05 of the plateau's 1",
       .command = engine_cmd,
       .derived = true});
}

// A hypothesis for why dt_p and v_p leave the plateau in the end phase while their ratio
// follows Phi: particle 1 as a ball bouncing in the force the chain presses it with,
// g = impulse density = 2 v / dt, which changes over n^(1/3) time units, many bounces; the
// bounce's action int p dx = v^3 / (3 g) ~ v^2 dt would then be an adiabatic invariant,
// v ~ kappa Phi^(1/3), dt ~ lambda Phi^(-2/3). The row tests it; the bounce's height v dt is
// reported beside it.
void eq16_end_action(Context& ctx, const std::vector<EngineRun>& runs) {
  json by_n = json::array();
  for (const EngineRun& r : runs)
    by_n.push_back({{"n", r.n},
                    {"action_deviation", r.action_deviation},
                    {"interval_deviation", r.interval_deviation},
                    {"height_deviation", r.height_deviation}});
  ctx.claims.add(
      {.id = "eq16_end_action",
       .section = "III, Eq. 16 (derived here)",
       .claim = "in the end phase dt_p and v_p leave the plateau but the bounce's action "
                "v_p v_{p+1} dt_p stays at kappa^2 lambda (adiabatic invariance)",
       .paper = "adiabatic invariant",
       .measured = {{"action_deviation", runs.back().action_deviation},
                    {"interval_deviation", runs.back().interval_deviation},
                    {"by_n", by_n}},
       .check = check::all({check::of("action_deviation", check::at_most(0.01)),
                            check::of("interval_deviation", check::above(0.03))}),
       .how = "impacts with tau = (t_p - 2n) / n^(1/3) in [-2, -0.5] at n = 10^6: the largest "
              "|v_p v_{p+1} dt_p / (kappa^2 lambda) - 1| at most 1% while the largest "
              "|dt_p / lambda - 1| exceeds the 3% of the plateau rule (the intervals do move)",
       .command = engine_cmd,
       .note = fmt::format(
           "over the same impacts at n = 10^6 the height v_p dt_p / (kappa lambda) moves by "
           "at most {:.3f}, the action by {:.3f}, the interval by {:.3f}",
           runs.back().height_deviation, runs.back().action_deviation,
           runs.back().interval_deviation),
       .derived = true});
}

// A(n) from the stored runs (or the engine's three sizes without them), and its fits.
struct StoredFits {
  std::string source, store_check, points;
  std::vector<StoredPoint> stored;
  std::vector<double> sn, sa;  // the sizes fitted and their A(n)
  json main_fit, fits = json::array(), scaled = json::array();
  double A_fit = 0, A_fit_error = 0;
};

StoredFits stored_fits(Context& ctx, const AsymptoteTheory& theory,
                       const std::vector<EngineRun>& runs) {
  // A(n) to 10^8: the stored runs, and these three compared with the stored runs of the same
  // sizes (equal to the last bits on the instruction set that made them).
  StoredFits result;
  std::string& source = result.source;
  std::vector<std::pair<double, double>> raw;
  result.stored = stored_points(ctx.settings.data_dirs, source, raw);
  const std::vector<StoredPoint>& stored = result.stored;
  double store_mismatch = -1;
  for (const EngineRun& r : runs)
    for (const auto& [n, A] : raw)
      if (n == r.n) store_mismatch = std::max(store_mismatch, std::abs(A - r.A));
  result.store_check = store_mismatch < 0
                           ? "No stored run has the sizes computed here"
                           : fmt::format(
                                 "The engine's runs here (10^4, 10^5, 10^6) differ from the "
                                 "stored ones by at most {:.1e} in A",
                                 store_mismatch);
  std::vector<double>&sn = result.sn, &sa = result.sa;
  for (const StoredPoint& p : stored) sn.push_back(p.n), sa.push_back(p.A);
  if (sn.size() < 4) {  // no store: the engine's three sizes alone
    sn = sizes_of(runs);
    sa.clear();
    for (const EngineRun& r : runs) sa.push_back(r.A);
  }
  // Fits with the theory's exponents over the sizes from `from` on.
  const auto fit_from = [&](double from, bool second_order) {
    std::vector<double> xn, xa;
    for (std::size_t i = 0; i < sn.size(); ++i)
      if (sn[i] >= from * 0.999) xn.push_back(sn[i]), xa.push_back(sa[i]);
    if (xn.size() < (second_order ? 4u : 3u)) return json(nullptr);
    const Fit f = second_order ? least_squares(xn, xa, {one, third, two_thirds})
                               : least_squares(xn, xa, {one, third});
    json out = {{"from", from},
                {"points", xn.size()},
                {"A_inf", f.coefficients[0]},
                {"A_inf_error", f.errors[0]},
                {"c1", f.coefficients[1]}};
    if (second_order) out["c2"] = f.coefficients[2];
    return out;
  };
  result.main_fit = fit_from(1e4, false);
  const json& main_fit = result.main_fit;
  json& fits = result.fits;
  for (double from : {std::pow(10.0, 3.5), 1e4, 1e5})
    for (bool second : {false, true}) {
      json f = fit_from(from, second);
      if (!f.is_null()) fits.push_back(f);
    }
  // The fit's error: its standard error, or the largest change of A_inf across the other
  // ranges and the n^(-2/3) term, whichever is larger.
  double& A_fit = result.A_fit;
  double& A_fit_error = result.A_fit_error;
  A_fit = main_fit.is_null() ? 0.0 : main_fit["A_inf"].get<double>();
  A_fit_error = main_fit.is_null() ? 0.0 : main_fit["A_inf_error"].get<double>();
  for (const json& f : fits)
    A_fit_error = std::max(A_fit_error, std::abs(f["A_inf"].get<double>() - A_fit));
  json& scaled = result.scaled;
  for (std::size_t i = 0; i < sn.size(); ++i)
    scaled.push_back(
        {{"n", sn[i]}, {"A", sa[i]}, {"scaled", (sa[i] - theory.A_inf) * std::cbrt(sn[i])}});
  std::string& points = result.points;
  for (const StoredPoint& p : stored)
    if (p.n >= 1e5 || &p == &stored.front())
      points += fmt::format("{}{} (n = {:.0f}{})", points.empty() ? "" : ", ", g6(p.A), p.n,
                            p.runs > 1 ? fmt::format(", mean of {} within 5%", p.runs) : "");
  return result;
}

const std::string asym_cmd =
    "build/restitution hard --n N --engine convolution --json  (N = 10^3..10^8; "
    "bench/convolution.py asymptote stores them in docs/data/eq16_asymptote.json)";

// Eq. 16's limit, and the derived constant, against the fitted A_inf.
void eq16_limit(Context& ctx, const AsymptoteTheory& theory, double A_closed, const StoredFits& f) {
  const std::vector<double>&sn = f.sn, &sa = f.sa;
  const double A_fit = f.A_fit, A_fit_error = f.A_fit_error;
  const json& fits = f.fits;
  const json& scaled = f.scaled;
  const std::string &points = f.points, &store_check = f.store_check, &source = f.source;
  const json fitted_measure = {{"A_inf", A_fit},
                               {"A_inf_error", A_fit_error},
                               {"A_derived", theory.A_inf},
                               {"A_derived_error", theory.A_inf_error},
                               {"A_largest", sa.back()},
                               {"n_largest", sn.back()},
                               {"fits", fits}};
  const std::string fit_how =
      "A(n) = (1 - eta) n^(2/3), stored runs n = 10^3..10^8 (dense windows of 21 sizes within 5% "
      "of 10^5 and 10^6 averaged, A oscillates with n); A_inf + c1 n^(-1/3) by least squares "
      "from n = 10^4 (the theory's correction; below, the oscillation dominates); its error the "
      "larger of the standard error and the change of A_inf for fits from 10^3.5 or 10^5 and "
      "with a c2 n^(-2/3) term";
  ctx.claims.add(
      {.id = "eq16_asymptote",
       .section = "III, Eq. 16",
       .claim =
           fmt::format("(1 - eta) n^(2/3) -> A = 0.6522 (Eq. 16's limit), tested to n = 10^{:.0f}",
                       std::log10(sn.back())),
       .paper = A_closed,
       .measured = fitted_measure,
       .check = check::within_errors(A_closed, 2, "A_inf", "A_inf_error"),
       .how = fit_how,
       .command = asym_cmd,
       .note = fmt::format(
           "A(n) = {}. Fitted A_inf = {:.5f} +- {:.5f}; derived (eq16_derived) {:.6f} +- "
           "{:.1e} (quadrature): Eq. 14's sharp end at t = 2n leaves out the end phase, whose "
           "Airy-shaped release changes the constant at order one. {}. Sizes read from {}",
           points, A_fit, A_fit_error, theory.A_inf, theory.A_inf_error, store_check, source)});
  ctx.claims.add(
      {.id = "eq16_derived",
       .section = "III, Eq. 16 (derived here)",
       .claim = "(1 - eta) n^(2/3) -> A_inf = (2 / (pi a)) int_0^inf |B(k)|^2 / k^2 dk, the end "
                "phase at leading order",
       .paper = theory.A_inf,
       .measured = fitted_measure,
       .check = check::within_errors(theory.A_inf, 2, "A_inf", "A_inf_error"),
       .how = fit_how + fmt::format("; the quadrature's error is {:.1e}", theory.A_inf_error),
       .command = asym_cmd,
       .note = fmt::format("derived A_inf = {:.6f} +- {:.1e} (quadrature); fitted {:.5f} +- "
                           "{:.5f}. Scaled residual (A(n) - A_inf) n^(1/3): {}",
                           theory.A_inf, theory.A_inf_error, A_fit, A_fit_error,
                           [&] {
                             std::string s;
                             for (const json& p : scaled)
                               if (p["n"].get<double>() >= 1e4)
                                 s += fmt::format("{}{:.3f} (n = {:.3g})", s.empty() ? "" : ", ",
                                                  p["scaled"].get<double>(), p["n"].get<double>());
                             return s;
                           }()),
       .derived = true});
}

// Eq. 16's exponent: the local slope of log(1 - eta) against log n over the last decade.
void eq16_beta(Context& ctx, const std::vector<double>& sn, const std::vector<double>& sa) {
  const std::size_t k = sn.size();
  std::size_t first = 0;
  for (std::size_t i = 0; i < k; ++i)
    if (sn[i] <= sn.back() / 9.99) first = i;
  const double local = -std::log((sa[k - 1] / std::pow(sn[k - 1], 2.0 / 3.0)) /
                                 (sa[first] / std::pow(sn[first], 2.0 / 3.0))) /
                       std::log(sn[k - 1] / sn[first]);
  ctx.claims.add({.id = "eq16_beta",
                  .section = "III, Eq. 16",
                  .claim = "Eq. 16's exponent: 1 - eta ~ n^(-beta) with beta = 2/3",
                  .paper = 2.0 / 3.0,
                  .measured = {{"local_beta", local}, {"from_n", sn[first]}, {"to_n", sn[k - 1]}},
                  .check = check::of("local_beta", check::within(2.0 / 3.0, 0.01)),
                  .how =
                      "the local exponent -d log(1 - eta) / d log n over the last stored decade; "
                      "0.01, the paper's two digits (Fig. 1's beta ~ 0.68 is a fit at small n)",
                  .command = asym_cmd,
                  .note = "the theory's c1 n^(-1/3) correction makes the local exponent 2/3 + "
                          "(c1 / 3A) n^(-1/3)"});
}

// The data of the asymptote's figure.
void eq16_asymptote_figure(Context& ctx, const AsymptoteTheory& theory, double A_closed,
                           const std::vector<EngineRun>& runs, const StoredFits& f) {
  const std::vector<double>&sn = f.sn, &sa = f.sa;
  const json& main_fit = f.main_fit;
  std::vector<double> spread;
  for (const StoredPoint& p : f.stored) spread.push_back(p.spread);
  if (spread.size() != sn.size()) spread.assign(sn.size(), 0.0);
  json fig = {{"n", sn},
              {"A", sa},
              {"A_window_error", spread},
              {"A_closed", A_closed},
              {"A_derived", theory.A_inf},
              {"A_inf", f.A_fit},
              {"A_inf_error", f.A_fit_error},
              {"fits", f.fits},
              {"scaled_residual", f.scaled},
              {"source", f.source}};
  if (!main_fit.is_null())
    fig["fit"] = {{"A_inf", main_fit["A_inf"]}, {"c1", main_fit["c1"]}, {"from", 1e4}};
  json engine = json::array();
  for (const EngineRun& r : runs)
    engine.push_back({{"n", r.n},
                      {"A", r.A},
                      {"low_mode", r.low_mode},
                      {"omega50", r.omega50},
                      {"tau_last", r.tau_last},
                      {"profile", r.profile}});
  fig["engine"] = engine;
  json profile = json::array();
  for (int i = 0; i <= 160; ++i) {
    const double tau = -3.5 + i * 0.025;
    profile.push_back({tau, end_profile(tau)});
  }
  fig["theory"] = {{"profile", profile},
                   {"profile_taus", profile_taus},
                   {"profile_window", profile_window},
                   {"tau0", theory.tau0},
                   {"low_mode", theory.low_mode},
                   {"omega50", theory.omega50},
                   {"omega90", theory.omega90}};
  ctx.out.figures["eq16_asymptote"] = fig;
}

}  // namespace

// Eq. 16's limit: the end-phase theory against the engine's runs, and A(n) from the stored long
// runs, in this order (the claims table keeps it).
void section3_asymptote(Context& ctx) {
  const AsymptoteTheory theory = asymptote_theory();
  const double A_closed = eq16_closed_form_A();
  eq16_sharp_end(ctx, theory, A_closed);
  const std::vector<EngineRun> runs = engine_runs();
  eq16_end_phase(ctx, theory, runs);
  eq16_end_profile(ctx, runs);
  eq16_end_action(ctx, runs);
  const StoredFits fits = stored_fits(ctx, theory, runs);
  eq16_limit(ctx, theory, A_closed, fits);
  eq16_beta(ctx, fits.sn, fits.sa);
  eq16_asymptote_figure(ctx, theory, A_closed, runs, fits);
}

}  // namespace restitution::reproduction
