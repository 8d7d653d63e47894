// The claims of paper Sec. V: soft walls (Eqs. 17-21).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "reproduce/claims.hpp"
#include "restitution/chain.hpp"
#include "restitution/hard_wall.hpp"
#include "restitution/perturbation.hpp"
#include "restitution/recorders.hpp"
#include "restitution/soft_wall.hpp"
#include "restitution/spectrum.hpp"
#include "restitution/stats.hpp"

namespace restitution::reproduction {
namespace {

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
  const SoftWallResult r = soft_wall(c, free, o, run_observer());
  require_final(r.stop_reason, "one-sided soft wall, " + c.name);
  return r.inelasticity;
}

}  // namespace

void section5_soft_wall(Context& ctx) {
  const bool quick = ctx.settings.quick;
  const Chain c = homogeneous(30, 1.0);
  const Spectrum free = spectrum(c);
  const double eta_hard = hard(c).eta;
  json cross;
  std::vector<double> zetas = log_space(1e-3, 1e4, quick ? 36 : 111), one, well, eq20, eq21;
  for (double z : zetas) {
    one.push_back(1 - one_sided_inelasticity(c, free, z));
    well.push_back(harmonic_well(c, free, z).eta);
    eq20.push_back(1 - perturbative_inelasticity(c, free, z));
    eq21.push_back(1 - asymptotic_inelasticity(30, 1.0, z));
  }
  ctx.out.figures["soft_wall_crossover"] = {
      {"chain", c.name}, {"zeta", zetas}, {"one_sided", one}, {"well", well},
      {"eq20", eq20},    {"eq21", eq21},  {"hard", eta_hard}, {"k_over_n", 1.0 / 30}};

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
    return harmonic_well(c, free, z).inelasticity / perturbative_inelasticity(c, free, z);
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
                 "Eq. 20 describes the soft-wall collision (exact one-sided wall)", 1.0, wall_ratio,
                 verdict(std::abs(wall_ratio - 1) <= 0.1),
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
  ctx.claims.add(
      "zeta_squared", "V, Eq. 21",
      "soft walls are elastic in the adiabatic limit, 1 - eta ~ zeta^2, for every chain", 2.0,
      exponents, verdict(all_two),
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

}  // namespace restitution::reproduction
