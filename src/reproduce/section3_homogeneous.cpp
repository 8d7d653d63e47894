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
namespace {

// One fitted parameter by both methods. The paper does not say how it fitted, so the method is
// part of the uncertainty: u = sqrt(se^2 + (log-log - direct)^2), se the log-log fit's standard
// error (the fit a log-log plot shows). One rule for every fitted claim: the paper's value
// within 2 u.
json fitted(double log_log, double log_log_error, double direct, double direct_error) {
  const double spread = log_log - direct;
  return {{"log_log", log_log},
          {"log_log_error", log_log_error},
          {"direct", direct},
          {"direct_error", direct_error},
          {"uncertainty", std::sqrt(log_log_error * log_log_error + spread * spread)}};
}
json fit_check(double paper) {
  return check::within_errors(paper, 2, "log_log", "uncertainty");
}
constexpr const char* fit_how =
    "log_log: least squares of log(1 - eta) on log n; direct: unweighted least squares of "
    "1 - eta = A n^-beta; u = sqrt(se_log_log^2 + (log_log - direct)^2), the method's spread "
    "counted as uncertainty since the paper does not name its fit";

// A(n) = A_inf + c n^-gamma through the points: gamma on a grid, (A_inf, c) by least squares.
struct Extrapolation {
  double A_inf = 0, gamma = 0;
};
Extrapolation extrapolate(const std::vector<double>& n, const std::vector<double>& a) {
  Extrapolation best;
  double best_rss = 1e300;
  for (int g = 5; g <= 200; ++g) {
    const double gamma = g / 100.0;
    double s1 = 0, sx = 0, sxx = 0, sy = 0, sxy = 0;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const double x = std::pow(n[i], -gamma);
      s1 += 1, sx += x, sxx += x * x, sy += a[i], sxy += x * a[i];
    }
    const double c = (s1 * sxy - sx * sy) / (s1 * sxx - sx * sx), A = (sy - c * sx) / s1;
    double rss = 0;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const double r = a[i] - A - c * std::pow(n[i], -gamma);
      rss += r * r;
    }
    if (rss < best_rss) best_rss = rss, best = {A, gamma};
  }
  return best;
}

// Fig. 1's two sweeps: n = 3..50 (the paper's) and its continuation to n = 10^4, each fitted
// both ways.
struct Fig1Sweeps {
  std::vector<double> ns, loss;            // n = 3..50, 1 - eta
  std::vector<double> ns_cont, loss_cont;  // n = 50..10^4, log-spaced
  PowerLaw fit, direct, fit_cont, direct_cont;
};

// Fig. 1: 1 - eta = A n^-beta over n = 3..50, and the same trend to n = 10^4.
Fig1Sweeps fig1_power_law(Context& ctx) {
  Fig1Sweeps f;
  for (std::size_t n = 3; n <= 50; ++n) {
    f.ns.push_back(static_cast<double>(n));
    f.loss.push_back(hard(homogeneous(n)).inelasticity);
  }
  f.fit = fit_power_law(f.ns, f.loss);
  f.direct = fit_power_law_nonlinear(f.ns, f.loss);
  // The same sizes with and without --quick, so that the verdict cannot depend on it.
  const std::size_t n_cont = 10000;
  for (std::size_t n : log_sizes(50, n_cont, 20)) {
    f.ns_cont.push_back(static_cast<double>(n));
    f.loss_cont.push_back(hard(homogeneous(n)).inelasticity);
  }
  f.fit_cont = fit_power_law(f.ns_cont, f.loss_cont);
  f.direct_cont = fit_power_law_nonlinear(f.ns_cont, f.loss_cont);
  const PowerLaw &fit = f.fit, &direct = f.direct, &fit_cont = f.fit_cont,
                 &direct_cont = f.direct_cont;
  const std::vector<double>&ns = f.ns, &loss = f.loss;
  const std::string sweep = "build/restitution hard --n N --json  (N = 3..50; inelasticity)";
  auto max_deviation = [&](double A, double beta) {
    double worst = 0;
    for (std::size_t i = 0; i < ns.size(); ++i)
      worst = std::max(worst, std::abs(A * std::pow(ns[i], -beta) / loss[i] - 1));
    return worst;
  };
  const std::string fit_note = fmt::format(
      "1 - eta = {} at n = 3, {} at n = 50. Largest deviation of a curve from the points over "
      "n = 3..50: the paper's {:.0f}%, the log-log fit's {:.0f}%, the direct fit's {:.0f}% (the "
      "oscillation the paper mentions)",
      g6(loss.front()), g6(loss.back()), 100 * max_deviation(0.75, 0.68),
      100 * max_deviation(fit.A, fit.beta), 100 * max_deviation(direct.A, direct.beta));
  ctx.claims.add({.id = "fig1_A",
                  .section = "III, Fig. 1",
                  .claim = "1 - eta fits 'very well a power law curve A n^-beta, with A ~ 0.75' "
                           "(n = 3..50)",
                  .paper = 0.75,
                  .measured = fitted(fit.A, fit.A_error, direct.A, direct.A_error),
                  .check = fit_check(0.75),
                  .how = fit_how,
                  .command = sweep,
                  .note = fit_note});
  ctx.claims.add({.id = "fig1_beta",
                  .section = "III, Fig. 1",
                  .claim = "the same fit: 'beta ~ 0.68'",
                  .paper = 0.68,
                  .measured = fitted(fit.beta, fit.beta_error, direct.beta, direct.beta_error),
                  .check = fit_check(0.68),
                  .how = fit_how,
                  .command = sweep,
                  .note = fit_note});
  ctx.claims.add(
      {.id = "fig1_continuation",
       .section = "III, Fig. 1",
       .claim =
           fmt::format("'the same trend is evident to n = 10^4': beta over n = 50..{}", n_cont),
       .paper = 0.68,
       .measured =
           fitted(fit_cont.beta, fit_cont.beta_error, direct_cont.beta, direct_cont.beta_error),
       // Not fit_check: over a range this wide the log-log and direct fits part by the
       // oscillation, and 2 u accepts beta anywhere in [0.46, 0.90]. The trend 'evident to
       // 10^4' is the paper's beta to its two digits.
       .check = check::of("log_log", check::within(0.68, 0.01)),
       .how = "log_log: least squares of log(1 - eta) on log n over n = 50..10^4 (20 log-spaced "
              "sizes); the paper's two digits, 0.68 +- 0.01",
       .command = "build/restitution hard --n N --json  (N log-spaced)",
       .note = fmt::format("A = {} (log-log) over the continuation; Eq. 16 predicts beta -> 2/3",
                           g6(fit_cont.A)),
       .alternatives = {
           {"fit rule (2 u)", fit_check(0.68)},
           {"Eq. 16's 2/3 +- 0.01", check::of("log_log", check::within(2.0 / 3.0, 0.01))}}});
  return f;
}

// Eq. 16's runs: A(n) = (1 - eta) n^(2/3) on log-spaced sizes, the run at the largest n (the
// plateau rows read it), and the closed form.
struct Eq16Runs {
  std::size_t n_big = 0;
  double integral = 0, A_closed = 0;
  std::vector<double> a_n, a_val;
  HardWallResult big;
};

// Eq. 16 in closed form; the runs it is compared with (and ctx's plateau, for Fig. 3's lines).
Eq16Runs eq16_closed_form(Context& ctx) {
  const bool quick = ctx.settings.quick;
  Eq16Runs q;
  // Eq. 16: 1 - eta ~ n^-2/3 (16 kappa^2 / (pi lambda^2)) I, I = int_0^inf sin^2(u^3/3) / u^2 du.
  // With s = u^3/3: I = 3^(-4/3) int_0^inf s^(-4/3) sin^2 s ds, and for 0 < mu < 2
  // int_0^inf s^(-mu-1) sin^2 s ds = -Gamma(-mu) cos(pi mu / 2) 2^(mu-1) (here mu = 1/3), so
  // I = 0.512226 (checked against quadrature in tests/cli/test_reproduce.py).
  q.n_big = quick ? 10000 : 100000;
  const std::size_t n_big = q.n_big;
  const double mu = 1.0 / 3.0;
  q.integral = std::pow(3.0, -4.0 / 3.0) *
               (-std::tgamma(-mu) * std::cos(pi * mu / 2) * std::pow(2.0, mu - 1));
  const double integral = q.integral;
  q.A_closed = 4.0 / pi * integral;  // lambda / kappa = 2
  const double A_closed = q.A_closed;
  // (1 - eta) n^(2/3) on sizes 10^3, 10^3.2, .., 10^4.4, the same in both modes so that
  // eq16_measured's verdict cannot depend on --quick (the range is what --quick can afford);
  // the plateau rows read the run at n_big, which the full run adds to the note.
  std::vector<double>&a_n = q.a_n, &a_val = q.a_val;
  HardWallResult& big = q.big;
  for (std::size_t n : log_sizes(1000, 25119, 8)) {
    const HardWallResult r = hard(homogeneous(n));
    a_n.push_back(static_cast<double>(n));
    a_val.push_back(r.inelasticity * std::pow(static_cast<double>(n), 2.0 / 3.0));
    if (n == n_big) big = r;
  }
  if (big.n != n_big) big = hard(homogeneous(n_big));
  ctx.lambda = big.lambda;
  ctx.kappa = big.kappa;
  ctx.claims.add(
      {.id = "eq16_closed_form",
       .section = "III, Eq. 16",
       .claim = "A = (16 kappa^2 / (pi lambda^2)) int_0^inf sin^2(u^3/3)/u^2 du ~ 0.6522 with "
                "lambda/kappa = 2",
       .paper = 0.6522,
       .measured = A_closed,
       .check = check::within(0.6522, 1e-4),
       .how = "the integral in closed form (Gamma functions); the paper's 4 digits",
       .command = reproduce_command,
       .note = fmt::format(
           "integral = {:.6f}; with the measured lambda, kappa at n = {}: A = {}", integral, n_big,
           g6(16 * big.kappa * big.kappa / (pi * big.lambda * big.lambda) * integral))});
  return q;
}

// A(n)'s trend: a least-squares line of A on log10 n, and A_inf + c n^-gamma with its error.
struct Eq16Trend {
  double slope = 0, slope_error = 0, line_at_largest = 0, line_error = 0;
  Extrapolation ex;
  double ex_error = 0;
};

// Shown, not judged (eq16_asymptote judges Eq. 16's limit once, to n = 10^8): A(n) is exact to
// ~1e-9 but oscillates with n by several per cent, so its trend is a straight line of A on
// log10 n through all sizes, with standard errors, and A_inf + c n^-gamma beside it.
Eq16Trend eq16_trend(const std::vector<double>& a_n, const std::vector<double>& a_val) {
  Eq16Trend out;
  const std::size_t m = a_val.size();
  std::vector<double> lx(m);
  const double count = static_cast<double>(m);
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < m; ++i)
    lx[i] = std::log10(a_n[i]), mx += lx[i] / count, my += a_val[i] / count;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < m; ++i)
    sxx += (lx[i] - mx) * (lx[i] - mx), sxy += (lx[i] - mx) * (a_val[i] - my);
  out.slope = sxy / sxx;
  double rss = 0;
  for (std::size_t i = 0; i < m; ++i) {
    const double r = a_val[i] - my - out.slope * (lx[i] - mx);
    rss += r * r;
  }
  const double s2 = m > 2 ? rss / (count - 2) : 0.0;
  out.slope_error = std::sqrt(s2 / sxx);
  const double x0 = lx.back() - mx;
  out.line_at_largest = my + out.slope * x0;
  out.line_error = std::sqrt(s2 * (1 / count + x0 * x0 / sxx));
  out.ex = extrapolate(a_n, a_val);
  if (m >= 4) {
    for (std::size_t drop : {std::size_t{0}, m - 1}) {
      std::vector<double> sn, sa;
      for (std::size_t i = 0; i < m; ++i)
        if (i != drop) sn.push_back(a_n[i]), sa.push_back(a_val[i]);
      out.ex_error = std::max(out.ex_error, std::abs(extrapolate(sn, sa).A_inf - out.ex.A_inf));
    }
  }
  return out;
}

// eq16_measured: A(n) against the closed form, shown over the range --quick computes too.
void eq16_measured(Context& ctx, const Eq16Runs& q) {
  const std::vector<double>&a_n = q.a_n, &a_val = q.a_val;
  const std::size_t m = a_val.size(), n_big = q.n_big;
  const double nn = static_cast<double>(n_big);
  const Eq16Trend tr = eq16_trend(a_n, a_val);
  std::string trend;
  for (std::size_t i = 0; i < m; ++i)
    trend += fmt::format("{}{} (n = {})", i ? ", " : "", g6(a_val[i]), a_n[i]);
  ctx.claims.add(
      {.id = "eq16_measured",
       .section = "III, Eq. 16",
       .claim = "(1 - eta) n^(2/3) -> A = 0.6522 as n -> infinity, 'in good agreement with our "
                "numerics' (n = 10^3..10^4.4 in both modes)",
       .paper = 0.6522,
       .measured = {{"A_largest", a_val.back()},
                    {"n_largest", a_n.back()},
                    {"trend_per_decade", tr.slope},
                    {"trend_error", tr.slope_error},
                    {"trend_upper", tr.slope + 2 * tr.slope_error},
                    {"line_at_largest", tr.line_at_largest},
                    {"line_upper", tr.line_at_largest + 2 * tr.line_error},
                    {"A_inf", tr.ex.A_inf},
                    {"A_inf_error", tr.ex_error},
                    {"gamma", tr.ex.gamma}},
       // Not judged: Eq. 16's constant is judged once, by eq16_asymptote over n = 10^3..10^8;
       // this row shows the range --quick computes itself.
       .check = nullptr,
       .how = "not judged here (eq16_asymptote judges Eq. 16's limit, to 10^8). A(n) = (1 - "
              "eta) n^(2/3) on log-spaced n from 10^3 to the largest, against the "
              "closed form; a least-squares line of A on log10 n: line_upper its value at the "
              "largest n plus 2 standard errors, trend_upper its slope plus 2 standard errors. "
              "A_inf: A_inf + c n^-gamma fitted, its error the change when the first or last "
              "size is left out",
       .command = "build/restitution hard --n N --json  (N = 10^3..10^4.4, inelasticity)",
       .note = fmt::format(
           "A(n) = {}; at n = {}: {}; the closed form is {}. The verdict on Eq. 16's limit is "
           "eq16_asymptote's (to 10^8; one disagreement, counted once)",
           trend, n_big, g6(q.big.inelasticity * std::pow(nn, 2.0 / 3.0)), g6(q.A_closed))});
}

// The plateau constants lambda, kappa and what follows from them, at the largest n.
void plateau_constants(Context& ctx, const HardWallResult& big, std::size_t n_big) {
  const double nn = static_cast<double>(n_big);
  const std::string big_cmd = fmt::format("build/restitution hard --n {} --json", n_big);
  auto plateau = [&](const char* id, const char* claim, double paper, double value,
                     const char* what) {
    ctx.claims.add({.id = id,
                    .section = "III",
                    .claim = claim,
                    .paper = paper,
                    .measured = value,
                    .check = check::within(paper, 5e-4),
                    .how = fmt::format("{} at n = {}; the paper's last digit", what, n_big),
                    .command = big_cmd});
  };
  plateau("lambda", "plateau interval dt_p -> lambda sqrt(m/k), lambda ~ 2.2995", 2.2995,
          big.lambda, "median dt_p / sqrt(m/k)");
  plateau("kappa", "plateau speed v_p -> kappa v_c, kappa ~ 1.1498", 1.1498, big.kappa,
          "median v_p / v_c");
  plateau("f_over_n", "impacts f ~ n / kappa ~ 0.8697 n", 0.8697,
          static_cast<double>(big.collisions) / nn, "f / n");
  ctx.claims.add({.id = "T_over_2n",
                  .section = "III",
                  .claim = "contact time T = t_f - t_1 ~ 2 n sqrt(m/k)",
                  .paper = 1.0,
                  .measured = big.contact_time / (2 * nn),
                  .check = check::within(1.0, 1e-3),
                  .how = fmt::format("T / (2 n sqrt(m/k)) at n = {}", n_big),
                  .command = big_cmd + "  (contact_time)"});
  ctx.claims.add({.id = "lambda_over_kappa",
                  .section = "III",
                  .claim = "lambda / kappa = 2 (from the impulse)",
                  .paper = 2.0,
                  .measured = big.lambda / big.kappa,
                  .check = check::within(2.0, 1e-3),
                  .how = fmt::format("measured lambda / kappa at n = {}", n_big),
                  .command = big_cmd});
}

// n = 2: the interval between impacts in closed form.
void n2_interval(Context& ctx) {
  const HardWallResult two = hard(homogeneous(2));
  const double dt2 = two.impact_times.size() > 1 ? two.impact_times[1] - two.impact_times[0] : 0;
  ctx.claims.add({.id = "n2_interval",
                  .section = "III",
                  .claim = "n = 2: dt_p = pi sqrt(m / 2k) ~ 2.2214 sqrt(m/k)",
                  .paper = pi / std::sqrt(2.0),
                  .measured = dt2,
                  .check = check::within_relative(pi / std::sqrt(2.0), 1e-9),
                  .how = "t_2 - t_1 of the n = 2, k = 1 chain; exact up to rounding",
                  .command = "build/restitution hard --n 2 --record impacts --out out/n2",
                  .note = fmt::format("f = {} impacts", two.collisions)});
}

// "eta is independent of all parameters for the homogeneous chain, except n": k sets the time
// scale and v_c the amplitude, so only rounding may differ.
void eta_scale_free(Context& ctx) {
  const std::size_t n_scale = 30;
  const double eta_ref = hard(homogeneous(n_scale)).eta;
  double worst_scale = 0;
  json scale_runs = json::array();
  for (const auto& [k, v] : std::vector<std::pair<double, double>>{
           {8.0, 1.0}, {1000.0, 1.0}, {1.0, 0.01}, {1.0, 100.0}, {1000.0, 100.0}}) {
    HardWallOptions o;
    o.velocity = v;
    const HardWallResult r = hard(homogeneous(n_scale, k), {}, o);
    worst_scale = std::max(worst_scale, std::abs(r.eta / eta_ref - 1));
    scale_runs.push_back({{"k", k}, {"velocity", v}, {"eta", r.eta}});
  }
  ctx.claims.add({.id = "eta_scale_free",
                  .section = "III",
                  .claim = "'eta is independent of all parameters for the homogeneous chain, "
                           "except n' (k and v_c)",
                  .paper = "independent",
                  .measured = {{"max_relative_change", worst_scale}, {"runs", scale_runs}},
                  .check = check::of("max_relative_change", check::at_most(1e-12)),
                  .how = "n = 30 with k in {1, 8, 1000} and v_c in {0.01, 1, 100} against k = "
                         "v_c = 1; rounding is all that may differ",
                  .command = "build/restitution hard --n 30 --k K --velocity V --json",
                  .note = fmt::format("eta = {:.15g} at k = v_c = 1", eta_ref)});
}

// Eq. 14: with dt_p = dt and v_p = v constant, E_j^(p) = (4 m v^2 / n)(1 - m omega_j^2 / 4k)
// sin^2(omega_j p dt / 2) / sin^2(omega_j dt / 2). Against the exact run with the plateau values.
void eq14(Context& ctx) {
  const std::size_t n14 = 100;
  const Chain c = homogeneous(n14);
  const Spectrum s = spectrum(c);
  ModeEnergyRecorder energies({1, 2, 3});
  ObserverList rec{&energies, run_observer()};
  const HardWallResult r = hard_wall(c, s, {}, &rec);
  require_final(r.stop_reason, "hard wall, " + c.name);
  const double dt = r.lambda, v = r.kappa;  // k = m = v_c = 1
  json per_mode = json::object();
  double worst = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    const double w = s.omega[k + 1];
    const double amplitude = 4 * v * v / static_cast<double>(n14) * (1 - w * w / 4);
    const std::vector<double> e = mode_column(energies, k);
    double peak = 0, deviation = 0;
    for (std::size_t p = 0; p < e.size(); ++p) {
      const double closed = amplitude * std::pow(std::sin(w * static_cast<double>(p) * dt / 2), 2) /
                            std::pow(std::sin(w * dt / 2), 2);
      peak = std::max(peak, closed);
      deviation = std::max(deviation, std::abs(e[p] - closed));
    }
    per_mode[fmt::format("E{}", k + 2)] = deviation / peak;
    worst = std::max(worst, deviation / peak);
  }
  ctx.claims.add(
      {.id = "eq14",
       .section = "III, Eq. 14",
       .claim = "with dt_p and v_p at their plateau values, E_j^(p) follows Eq. 14",
       .paper = "Eq. 14",
       .measured = per_mode,
       .check = check::each(check::at_most(0.1)),
       .how = "max_p |E_j^(p) - Eq. 14| / max_p Eq. 14 for j = 2, 3, 4, n = 100, dt = lambda, "
              "v = kappa of the same run; Eq. 14 is the paper's leading-order picture, so 10% "
              "of the peak",
       .command = "build/restitution hard --n 100 --record modes",
       .note = fmt::format("plateau dt = {}, v = {} (n = {})", g6(dt), g6(v), n14)});
}

// Fig. 1's data: both sweeps and their fits, Eq. 16's line and A(n).
void fig01(Context& ctx, const Fig1Sweeps& f, const Eq16Runs& q) {
  json fig;
  fig["n"] = f.ns;
  fig["one_minus_eta"] = f.loss;
  fig["fit"] = {{"A", f.fit.A}, {"beta", f.fit.beta}};
  fig["direct_fit"] = {{"A", f.direct.A}, {"beta", f.direct.beta}};
  fig["paper_fit"] = {{"A", 0.75}, {"beta", 0.68}};
  fig["continuation"] = {{"n", f.ns_cont},
                         {"one_minus_eta", f.loss_cont},
                         {"fit", {{"A", f.fit_cont.A}, {"beta", f.fit_cont.beta}}}};
  fig["eq16"] = {{"A", q.A_closed}, {"beta", 2.0 / 3.0}};
  fig["largest"] = {{"n", q.n_big}, {"one_minus_eta", q.big.inelasticity}};
  fig["eq16_trend"] = {{"n", q.a_n}, {"A", q.a_val}};
  ctx.out.figures["fig01"] = fig;
}

}  // namespace

// Fig. 1, Eq. 16, the plateau constants, and eta's independence of k and v_c (Sec. III), in
// this order (the claims table keeps it).
void section3_homogeneous(Context& ctx) {
  const Fig1Sweeps fig1 = fig1_power_law(ctx);
  const Eq16Runs eq16 = eq16_closed_form(ctx);
  eq16_measured(ctx, eq16);
  plateau_constants(ctx, eq16.big, eq16.n_big);
  n2_interval(ctx);
  eta_scale_free(ctx);
  eq14(ctx);
  fig01(ctx, fig1, eq16);
}

namespace {

// The largest |x_p / median - 1| over p in [from, to) (0-based indices into x).
double largest_deviation(const std::vector<double>& x, std::size_t from, std::size_t to) {
  const double plateau = median(x);
  double worst = 0;
  for (std::size_t p = from; p < to && p < x.size(); ++p)
    worst = std::max(worst, std::abs(x[p] / plateau - 1));
  return worst;
}

// "Significantly" off the plateau: more than 3%, the rule Sec. IV's phase break uses too.
constexpr double plateau_tolerance = 0.03;

const char* const nine_command =
    "build/restitution hard --n 9 --k 8 --record modes,impacts,trajectory";

// Figs. 2-4's data from the n = 9, k = 8 run; dt_star = dt_p / sqrt(m/k).
void nine_figures(Context& ctx, const HardWallResult& r, const TrajectoryRecorder& trajectory,
                  const ModeEnergyRecorder& energies, const std::vector<double>& dt_star) {
  ctx.out.figures["fig02"] = {
      {"chain", "homogeneous chain, n = 9, k = 8"},
      {"trajectory", trajectory_json(trajectory.trajectory())},
      {"impact_times", r.impact_times},
      {"fronts", fronts_json(fronts(trajectory.trajectory(), 1.0, median(intervals(r))))},
      {"sound_speed", std::sqrt(8.0)}};
  ctx.out.figures["fig03"] = {{"chain", "homogeneous chain, n = 9, k = 8"},
                              {"dt_star", dt_star},
                              {"v_star", r.impact_speeds},
                              {"lambda", ctx.lambda},
                              {"kappa", ctx.kappa},
                              {"paper", {{"lambda", 2.2995}, {"kappa", 1.1498}}}};
  ctx.out.figures["fig04"] = {{"chain", "homogeneous chain, n = 9, k = 8"},
                              {"energies", energies.energies()},
                              {"total_energy", 0.5 * 9.0}};
}

// Fig. 3: "these only deviate significantly from their plateau values for the first and last
// collisions": dt_p for p = 2..f-2 and v_p for p = 2..f-1 stay within the plateau rule.
void fig3_plateau(Context& ctx, const std::vector<double>& dt_star, const std::vector<double>& v) {
  const double dt_inner = largest_deviation(dt_star, 1, dt_star.size() - 1);
  const double v_inner = largest_deviation(v, 1, v.size() - 1);
  ctx.claims.add({.id = "fig3_plateau",
                  .section = "III, Fig. 3",
                  .claim =
                      "dt_p and v_p 'only deviate significantly from their plateau values for the "
                      "first and last collisions' (n = 9, k = 8)",
                  .paper = "plateau between the first and last",
                  .measured = {{"dt_inner", dt_inner},
                               {"v_inner", v_inner},
                               {"dt_first", std::abs(dt_star.front() / median(dt_star) - 1)},
                               {"v_first", std::abs(v.front() / median(v) - 1)}},
                  .check = check::all({check::of("dt_inner", check::at_most(plateau_tolerance)),
                                       check::of("v_inner", check::at_most(plateau_tolerance))}),
                  .how = "largest |x_p / median - 1| over dt_p, p = 2..f-2, and v_p, p = 2..f-1; "
                         "'significantly' as in Sec. IV's phase rule, 3%",
                  .command = nine_command});
}

// "From its value for n = 2 ... dt_p gradually rises to lambda sqrt(m/k); similarly v_p rises
// from v_c to kappa v_c": the plateau (median) against n.
void fig3_rise(Context& ctx) {
  std::vector<double> sizes, dt_med, v_med;
  for (std::size_t n : {2u, 3u, 4u, 6u, 9u, 16u, 32u, 64u, 128u, 256u, 512u, 1024u}) {
    const HardWallResult h = hard(homogeneous(n));
    sizes.push_back(static_cast<double>(n));
    dt_med.push_back(h.lambda);
    v_med.push_back(h.kappa);
  }
  const std::string rise_note = [&] {
    std::string s;
    for (std::size_t i = 0; i < sizes.size(); ++i)
      s += fmt::format("{}n = {}: {}, {}", i ? "; " : "median dt_p*, v_p*: ", sizes[i],
                       g6(dt_med[i]), g6(v_med[i]));
    const auto top = std::max_element(dt_med.begin(), dt_med.end()) - dt_med.begin();
    return s + fmt::format(". dt_p* is largest at n = {} ({}), against {} at n = {}",
                           sizes[static_cast<std::size_t>(top)],
                           g6(dt_med[static_cast<std::size_t>(top)]), g6(dt_med.back()),
                           sizes.back());
  }();
  // One row each: the two halves of the sentence can part (dt falls to lambda from above for
  // n >= 6 while v rises), and one row for both would hide which.
  ctx.claims.add(
      {.id = "fig3_rise_dt",
       .section = "III, Fig. 3",
       .claim = "the plateau interval 'gradually rises' with n, from pi sqrt(m/2k) at n = 2 to "
                "lambda sqrt(m/k)",
       .paper = "rising",
       .measured = {{"spearman", spearman(sizes, dt_med)}, {"dt", dt_med}},
       .check = check::of("spearman", check::at_least(0.9)),
       .how = "Spearman rank correlation of the median dt_p / sqrt(m/k) with n, n = 2..1024; "
              "'gradually rises' read as at least 0.9",
       .command = "build/restitution hard --n N --json  (lambda)",
       .note = rise_note});
  ctx.claims.add(
      {.id = "fig3_rise_v",
       .section = "III, Fig. 3",
       .claim = "the plateau speed 'similarly' rises with n, from v_c to kappa v_c",
       .paper = "rising",
       .measured = {{"spearman", spearman(sizes, v_med)}, {"v", v_med}},
       .check = check::of("spearman", check::at_least(0.9)),
       .how = "Spearman rank correlation of the median v_p / v_c with n, n = 2..1024; at least 0.9",
       .command = "build/restitution hard --n N --json  (kappa)",
       .note = rise_note});
}

// Fig. 2: "a well defined front ... propagates up and down it at the speed of sound
// v_s = a sqrt(k/m)". Measured on a chain long enough to fit the front's speed away from the ends.
void front_speed_claim(Context& ctx) {
  const std::size_t nf = 100;
  const Chain h = homogeneous(nf);
  TrajectoryRecorder path(h, 0.05, 0.25);
  const HardWallResult hr = hard(h, {&path});
  const Fronts f = fronts(path.trajectory(), 1.0, median(intervals(hr)));
  const double down = front_speed(f.compression, nf / 4, 3 * nf / 4);
  const double up = front_speed(f.release, nf / 4, 3 * nf / 4);
  ctx.claims.add(
      {.id = "front_speed",
       .section = "III, Fig. 2",
       .claim = "the compression front 'propagates up and down [the chain] at the speed of "
                "sound v_s = a sqrt(k/m)'",
       .paper = 1.0,
       .measured = {{"compression_front", down}, {"release_front", up}},
       .check = check::all({check::of("compression_front", check::within_relative(1.0, 0.02)),
                            check::of("release_front", check::within_relative(1.0, 0.02))}),
       .how = "n = 100, k = 1: the time each particle is stopped (velocity above -v_c/2) and "
              "sent back (above +v_c/2), a straight line through particles 25..75; its speed "
              "in a sqrt(k/m), within 2%",
       .command = "build/restitution hard --n 100 --record trajectory"});
}

// Fig. 4: the energy the c.m. mode loses goes to j = 2 and back; E_2..E_4's oscillations.
void fig4_claims(Context& ctx, const ModeEnergyRecorder& energies, const HardWallResult& r) {
  auto column = [&](std::size_t j) { return mode_column(energies, j); };
  const std::vector<double> e2 = column(1);
  const auto peak = static_cast<std::size_t>(std::max_element(e2.begin(), e2.end()) - e2.begin());
  ctx.claims.add(
      {.id = "fig4_exchange",
       .section = "III, Fig. 4a",
       .claim = "'most of the energy lost by the c.m. mode is acquired by the lowest frequency "
                "(j = 2) mode during 0 <= p <= 4, and redeposited ... during 4 <= p <= 8' (f = 8)",
       .paper = {{"peak_p", 4}, {"f", 8}},
       .measured = {{"peak_p", peak}, {"f", r.collisions}},
       .check =
           check::all({check::of("peak_p", check::equals(4)), check::of("f", check::equals(8))}),
       .how = "the p of max E_2^(p), and f, exactly",
       .command = nine_command});
  for (std::size_t j = 2; j <= 4; ++j) {
    ctx.claims.add(
        {.id = fmt::format("fig4_E{}", j),
         .section = "III, Fig. 4",
         .claim = fmt::format(
             "E_{} has 'almost made {} complete oscillation(s) from E = 0 and back'", j, j - 1),
         .paper = {{"oscillations", j - 1}},
         .measured = oscillation_measurement(column(j - 1)),
         .check = oscillation_check(j),
         .how = oscillation_how,
         .command = nine_command,
         .note = j == 4 ? "the paper: the trend breaks down for larger j, already for j = 4" : ""});
  }
}

}  // namespace

// Figs. 2-4: the n = 9, k = 8 chain; the front speed and the plateau's rise with n, in this
// order (the claims table keeps it).
void section3_nine(Context& ctx) {
  const Chain c = homogeneous(9, 8.0);
  ModeEnergyRecorder energies(all_modes(c));
  TrajectoryRecorder trajectory(c, 0.01, 0.25);
  const HardWallResult r = hard(c, {&energies, &trajectory});
  const double unit = std::sqrt(1.0 / 8.0);
  std::vector<double> dt_star;
  for (double dt : intervals(r)) dt_star.push_back(dt / unit);
  nine_figures(ctx, r, trajectory, energies, dt_star);
  fig3_plateau(ctx, dt_star, r.impact_speeds);
  fig3_rise(ctx);
  front_speed_claim(ctx);
  fig4_claims(ctx, energies, r);
}

// Fig. 5: the n = 1001, k = 1000 chain's trapped energy by frequency.
void section3_fig5(Context& ctx) {
  const Chain c = homogeneous(1001, 1000.0);
  FinalModeRecorder final_modes;
  const HardWallResult r = hard(c, {&final_modes});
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
  ctx.claims.add(
      {.id = "fig5_range",
       .section = "III, Fig. 5",
       .claim = "'most of the lost energy resides in the lower frequency modes, in the "
                "approximate range 0 < omega < n^(1/3) sqrt(k/m)' (= 316 for n = 1001, k = 1000)",
       .paper = "most (> 1/2)",
       .measured = {{"share_below_bound", below_printed / lost},
                    {"band_edge", w.back()},
                    {"printed_bound", printed}},
       .check = nullptr,
       .how = "as printed the bound lies above the band edge 2 sqrt(k/m), so every mode is "
              "below it and the share is 1 whatever the dynamics: the claim cannot fail, so it "
              "is not tested (fig5_scale says where the energy is)",
       .command = cmd});
  // Where the lost energy does sit: the frequencies below which half and 90% of it lie.
  double cumulative = 0, w50 = 0, w90 = 0;
  for (std::size_t j = 1; j < E.size(); ++j) {
    cumulative += E[j];
    if (w50 == 0 && cumulative >= 0.5 * lost) w50 = w[j];
    if (w90 == 0 && cumulative >= 0.9 * lost) w90 = w[j];
  }
  ctx.claims.add(
      {.id = "fig5_scale",
       .section = "III, Fig. 5",
       .claim = "the frequency scale of the lost energy (the printed bound cannot test it)",
       .paper = "n^(1/3) sqrt(k/m) = 316",
       .measured = {{"omega_50", w50}, {"omega_90", w90}, {"omega_50_over_scale", w50 / scale}},
       .check = nullptr,
       .how = "omega_50, omega_90: half, 90% of sum_{j>=2} E_j^(f) lies below them; scale = "
              "n^(-1/3) sqrt(k/m)",
       .command = cmd,
       .note = fmt::format(
           "omega_50 = {:.3g} n^(-1/3) sqrt(k/m): Eq. 16's variable u ~ j n^(-2/3) makes "
           "n^(-1/3) sqrt(k/m) = {:.3g} the natural scale, which the printed n^(1/3) may mean; "
           "below it lies {:.3f}, below pi times it {:.3f}. 1 - eta = {}",
           w50 / scale, scale, below_scale / lost, below_pi_scale / lost, g6(r.inelasticity))});
  ctx.out.figures["fig05"] = {{"chain", "homogeneous chain, n = 1001, k = 1000"},
                              {"omega", std::vector<double>(w.begin() + 1, w.end())},
                              {"energy", std::vector<double>(E.begin() + 1, E.end())},
                              {"printed_bound", printed},
                              {"scale", scale}};
}

}  // namespace restitution::reproduction
