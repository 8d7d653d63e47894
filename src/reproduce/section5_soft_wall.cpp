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

// The crossover figure: the one-sided wall, the well and Eqs. 20-21 against zeta, n = 30.
void soft_wall_crossover(Context& ctx, const Chain& c, const Spectrum& free) {
  const bool quick = ctx.settings.quick;
  const double eta_hard = hard(c).eta;
  json cross;
  std::vector<double> zetas = log_space(1e-5, 1e4, quick ? 46 : 145), one, well, eq20, eq21;
  for (double z : zetas) {
    one.push_back(1 - one_sided_inelasticity(c, free, z));
    well.push_back(harmonic_well(c, free, z).eta);
    eq20.push_back(1 - perturbative_inelasticity(c, free, z));
    eq21.push_back(1 - asymptotic_inelasticity(30, 1.0, z));
  }
  ctx.out.figures["soft_wall_crossover"] = {{"chain", "homogeneous chain, n = 30, k = 1"},
                                            {"zeta", zetas},
                                            {"one_sided", one},
                                            {"well", well},
                                            {"eq20", eq20},
                                            {"eq21", eq21},
                                            {"hard", eta_hard},
                                            {"k_over_n", 1.0 / 30}};
}

// Eq. 21 against Eq. 20, n -> infinity at zeta << k/n.
void eq21_vs_eq20(Context& ctx) {
  const bool quick = ctx.settings.quick;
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
  ctx.claims.add(
      {.id = "eq21_vs_eq20",
       .section = "V, Eq. 21",
       .claim = "Eq. 21, 2 zeta^2 n^2 / (3 pi^4 k^2), 'gives the leading term [of Eq. 20] in the "
                "thermodynamic limit'",
       .paper = 1.0,
       .measured = last_ratio,
       .check = check::within(1.0, 0.05),
       .how = "Eq. 20 / Eq. 21 at the largest n, zeta = 10^-3 k/n",
       .command = "build/restitution soft --n N --zeta Z --model well --json  (eta_perturbative, "
                  "eta_asymptotic)",
       .note = fmt::format("ratio -> pi^4/30 = {:.6f}: Eq. 21 replaces sum_q q^-4 = pi^4/90 "
                           "(dominated by q = 1, 2) with the integral from q = 1, which is 1/3. "
                           "Ratios: {}",
                           std::pow(pi, 4) / 30, ratios.dump())});
}

// Eq. 20 against the exact models, averaged over a zeta window (phases).
void eq20_vs_exact(Context& ctx, const Chain& c, const Spectrum& free) {
  const double z0 = 1e-5;
  const int samples = 200;  // the window sizes do not depend on --quick: one verdict
  const double well_ratio = window_average(z0, samples, [&](double z) {
    return harmonic_well(c, free, z).inelasticity / perturbative_inelasticity(c, free, z);
  });
  const double wall_ratio = window_average(z0, 64, [&](double z) {
    return one_sided_inelasticity(c, free, z) / perturbative_inelasticity(c, free, z);
  });
  ctx.claims.add(
      {.id = "eq20_vs_well",
       .section = "V, Eq. 20",
       .claim = "Eq. 20 gives 1 - eta of the harmonic-well collision (half a period of mode 1)",
       .paper = 1.0,
       .measured = well_ratio,
       .check = check::within(1.0, 0.1),
       .how = "exact well / Eq. 20, n = 30, averaged over zeta in [1e-5, 1.5e-5) (the phases "
              "make one zeta erratic)",
       .command = "build/restitution soft --n 30 --zeta 1e-5 --model well --json",
       .note = fmt::format("the exact inelasticity is 2 sum_{{j>=2}} c_j^2 (1 + cos phi_j): the "
                           "lowest mode of K' is not pure c.m. motion, a term Eq. 20 leaves out; "
                           "{:.3g} times Eq. 20 on average over the window",
                           well_ratio)});
  ctx.claims.add(
      {.id = "eq20_vs_one_sided",
       .section = "V, Eq. 20",
       .claim = "Eq. 20 describes the soft-wall collision (exact one-sided wall)",
       .paper = 1.0,
       .measured = wall_ratio,
       .check = check::within(1.0, 0.1),
       .how = "exact one-sided wall / Eq. 20, n = 30, averaged over zeta in [1e-5, 1.5e-5)",
       .command = "build/restitution soft --n 30 --zeta 1e-5 --json",
       .note = "the one-sided wall's single contact is, to first order, the well's half period: "
               "the same factor over Eq. 20 as eq20_vs_well"});
}

// Eq. 17, (omega'_j)^2 = omega_j^2 + (zeta/m)(g . e_j)^2, and omega'_1 = sqrt(zeta / n m) "for
// all chains", against the exact spectrum of K' at zeta = 10^-4 k_min / n: second order is
// then ~zeta / omega_2^2 ~ 10^-4 n / pi^2 relative, so 1% separates first order from wrong.
void eq17(Context& ctx, const std::vector<Chain>& chains) {
  json eq17 = json::object(), lowest = json::object();
  for (const Chain& ch : chains) {
    const Spectrum fs = spectrum(ch);
    const double zeta = 1e-4 * *std::min_element(ch.springs.begin(), ch.springs.end()) /
                        static_cast<double>(ch.size());
    const Spectrum exact = wall_spectrum(ch, zeta);
    const std::vector<double> first = first_order_frequencies(ch, fs, zeta);
    // A shift is compared only where the computed omega'^2 - omega^2 keeps 8 of its 16 digits:
    // modes with (g . e_j)^2 ~ 1e-19 (a node at the wall) shift by less than omega^2's rounding.
    double worst = 0;
    int compared = 0;
    for (std::size_t j = 0; j < fs.size(); ++j) {
      const double w2 = fs.omega[j] * fs.omega[j];
      const double predicted = zeta / ch.masses[0] * fs.g[j] * fs.g[j];
      if (!(predicted > 1e-8 * std::max(w2, predicted))) continue;
      const double shift = exact.omega[j] * exact.omega[j] - w2;
      worst = std::max(worst, std::abs(shift / predicted - 1));
      ++compared;
    }
    eq17[ch.name] = {{"worst", worst}, {"modes", compared}};
    double mass = 0;
    for (double m : ch.masses) mass += m;
    lowest[ch.name] = exact.omega[0] / std::sqrt(zeta / mass);
  }
  ctx.claims.add(
      {.id = "eq17",
       .section = "V, Eq. 17",
       .claim = "first order: (omega'_j)^2 = omega_j^2 + (zeta/m)(g . e_j)^2",
       .paper = "Eq. 17",
       .measured = eq17,
       .check = check::each(check::of("worst", check::at_most(0.01))),
       .how = "max_j |exact shift of omega_j^2 / Eq. 17's - 1| for three chains, zeta = 10^-4 "
              "k_min / n, over the modes whose shift is resolved (above 1e-8 omega_j^2)",
       .command = "build/restitution soft --n 30 --zeta Z --model well --json"});
  ctx.claims.add(
      {.id = "omega1_all_chains",
       .section = "V, Eq. 17",
       .claim = "'omega'_1 = sqrt(zeta / n m), for all chains'",
       .paper = 1.0,
       .measured = lowest,
       .check = check::each(check::within(1.0, 0.01)),
       .how = "the exact lowest omega' over sqrt(zeta / M), three chains, zeta = 10^-4 k_min / n",
       .command = "build/restitution soft --n 30 --zeta Z --model well --json"});
}

// Eq. 19 against the exact amplitudes. The initial state (y = 0, every velocity -v_c) has
// C'_j = -i v_c (M^{1/2} 1 . e'_j) on the exact eigenvectors e'_j of K'; since K' 1 = zeta e_1
// exactly, (M^{1/2} 1 . e'_j) = zeta g'_j / (sqrt(m_1) omega'_j^2). Eq. 19's j = 1 term is
// |C'_1| = v_c where this gives v_c sqrt(M): its C' are per sqrt(M), and so are these.
void eq19(Context& ctx) {
  json eq19 = json::object();
  double eq19_worst = 0;
  for (std::size_t n : {10u, 30u, 100u}) {
    const Chain h = homogeneous(n, 1.0);
    const Spectrum fs = spectrum(h);
    const double zeta = 0.1 / static_cast<double>(n * n);
    const Spectrum exact = wall_spectrum(h, zeta);
    const std::vector<double> ratio = first_order_amplitudes(h, fs, zeta);  // C'_j / C'_1
    const double root_mass = std::sqrt(h.total_mass()), v_c = 1.0;
    std::vector<double> amp(n);  // |C'_j| exact, per sqrt(M)
    for (std::size_t j = 0; j < n; ++j)
      amp[j] = v_c * zeta * exact.g[j] /
               (std::sqrt(h.masses[0]) * exact.omega[j] * exact.omega[j] * root_mass);
    // The same projections summed over the eigenvectors themselves (the three-term recurrence
    // of K' u = omega'^2 M u from u_1 = g'_j / sqrt(m_1)): a check of the identity.
    double projection_check = 0;
    for (std::size_t j = 0; j < n; ++j) {
      const double lambda = exact.omega[j] * exact.omega[j];
      double before = 0, u = exact.g[j] / std::sqrt(h.masses[0]), sum = h.masses[0] * u;
      for (std::size_t i = 0; i + 1 < n; ++i) {
        const double left = i == 0 ? zeta : h.springs[i - 1];
        const double next =
            ((left + h.springs[i] - lambda * h.masses[i]) * u - left * before) / h.springs[i];
        before = u, u = next;
        sum += h.masses[i + 1] * u;
      }
      projection_check =
          std::max(projection_check, std::abs(std::abs(sum) / root_mass / amp[j] - 1));
    }
    const double largest = *std::max_element(amp.begin() + 1, amp.end());
    double worst = 0;
    int compared = 0;
    for (std::size_t j = 1; j < n; ++j) {
      if (amp[j] < 1e-3 * largest) continue;
      worst = std::max(worst, std::abs(v_c * std::abs(ratio[j]) / amp[j] - 1));
      ++compared;
    }
    eq19_worst = std::max(eq19_worst, worst);
    eq19[fmt::format("n={}", n)] = {{"largest_relative_error", worst},
                                    {"modes", compared},
                                    {"cm_amplitude", amp[0] / v_c},
                                    {"projection_check", projection_check}};
  }
  ctx.claims.add(
      {.id = "eq19",
       .section = "V, Eq. 19",
       .claim = "first order: C'_j = -i v_c [delta_j1 + (1 - delta_j1) (zeta / (m sqrt n)) "
                "(g . e_j) / omega_j^2]",
       .paper = "Eq. 19",
       .measured = {{"largest_relative_error", eq19_worst}, {"by_n", eq19}},
       .check = check::of("largest_relative_error", check::at_most(0.05)),
       .how = "|C'_j| of Eq. 19 against the exact |c_j|: the initial state (y = 0, velocities "
              "-v_c) projected on the normalised eigenvectors of K' = K + zeta e_1 e_1^T, "
              "-i v_c (M^{1/2} 1 . e'_j) = -i v_c zeta g'_j / (sqrt(m) omega'_j^2) (K' 1 = zeta "
              "e_1), divided by sqrt(M) = sqrt(n m): Eq. 19's j = 1 term is |C'_1| = v_c, so its "
              "C' are per sqrt(n) of the c.m. amplitude (cm_amplitude: the exact |c_1| / "
              "(v_c sqrt n), 1 to O(zeta)). Magnitudes only (eigenvector signs are arbitrary); "
              "homogeneous n = 10, 30, 100 at zeta = 0.1 k / n^2 (zeta / (m omega_2^2) ~ 0.01, "
              "adiabatic), over j >= 2 with |c_j| >= 1e-3 max_{j>=2} |c_j|; first order read as "
              "within 5%. projection_check: the same projections summed over the eigenvectors "
              "from their three-term recurrence",
       .command = "build/restitution soft --n N --zeta Z --model well --json"});
}

// 1 - eta ~ zeta^2 as zeta -> 0 for every chain (exact one-sided wall).
void zeta_squared(Context& ctx, const std::vector<Chain>& chains) {
  json exponents = json::object();
  for (const Chain& ch : chains) {
    const Spectrum fs = spectrum(ch);
    std::vector<double> zs, loss;
    for (double base : {1e-6, 1e-5, 1e-4, 1e-3}) {
      const double z = base / static_cast<double>(ch.size());
      zs.push_back(z);
      loss.push_back(
          window_average(z, 32, [&](double zz) { return one_sided_inelasticity(ch, fs, zz); }));
    }
    exponents[ch.name] = -fit_power_law(zs, loss).beta;
  }
  ctx.claims.add(
      {.id = "zeta_squared",
       .section = "V, Eq. 21",
       .claim = "'all harmonic chains have eta = 1 in the adiabatic limit', approached as zeta^2",
       .paper = 2.0,
       .measured = exponents,
       .check = check::each(check::within(2.0, 0.1)),
       .how = "fitted exponent of the window-averaged one-sided 1 - eta over zeta = "
              "10^-6..10^-3 k/n, each chain",
       .command = "build/restitution soft --preset P --n N --zeta-scan 1e-7:1e-4:31"});
}

// Inelasticity grows with n at fixed small zeta: Eq. 21's n^2 for the homogeneous chain, and
// "we expect growth in inelasticity for all chains". Every chain grows with its springs held
// fixed, as Eq. 21's k is (the cushioned chain scaled to k_w = 1, k_s = 5): the preset's
// K = 1 normalisation stiffens the springs as n grows, and with K fixed Eq. 21 itself,
// 2 zeta^2 n^2 / (3 pi^4 k^2) = 2 zeta^2 / (3 pi^4 K^2), no longer grows. That reading is
// reported beside it.
void soft_growth(Context& ctx) {
  json growth = json::object(), growth_fixed_K = json::object();
  double homogeneous_growth = 0;
  auto exponent_of = [&](auto&& make) {
    std::vector<double> ns, loss;
    for (std::size_t n : {10u, 30u, 100u, 300u}) {
      const Chain h = make(n);
      const Spectrum fs = spectrum(h);
      ns.push_back(static_cast<double>(n));
      loss.push_back(
          window_average(1e-5, 16, [&](double zz) { return one_sided_inelasticity(h, fs, zz); }));
    }
    return -fit_power_law(ns, loss).beta;
  };
  homogeneous_growth = exponent_of([](std::size_t n) { return homogeneous(n, 1.0); });
  growth["homogeneous k = 1"] = homogeneous_growth;
  growth["cushioned k_w = 1, k_s = 5"] = exponent_of([](std::size_t n) {
    Chain scaled = cushioned(n, 0.2);
    const double k_w = scaled.springs.front();
    for (double& k : scaled.springs) k /= k_w;
    return scaled;
  });
  growth["random seed 1"] = exponent_of([](std::size_t n) { return random_chain(n, 1); });
  growth_fixed_K["cushioned preset (K = 1)"] =
      exponent_of([](std::size_t n) { return cushioned(n, 0.2); });
  ctx.claims.add(
      {.id = "soft_growth",
       .section = "V, Eq. 21",
       .claim = "'inelasticity actually increases with increasing n in soft wall collisions', as "
                "n^2 (Eq. 21, homogeneous chain)",
       .paper = 2.0,
       .measured = homogeneous_growth,
       .check = check::all({check::above(0.0), check::within(2.0, 0.2)}),
       .how = "fitted exponent of the one-sided 1 - eta over n = 10..300 at zeta = 1e-5 k",
       .command = "build/restitution soft --n N --zeta 1e-5 --json"});
  ctx.claims.add(
      {.id = "soft_growth_all",
       .section = "V",
       .claim = "'we expect growth in inelasticity for all chains as n -> infinity'",
       .paper = "grows",
       .measured = growth,
       .check = check::each(check::above(0.0)),
       .how = "the same fitted exponent, n = 10..300 at zeta = 1e-5, for homogeneous, cushioned "
              "(k_w/k_s = 0.2) and random chains with their springs held fixed: positive",
       .command = "build/restitution soft --preset P --n N --zeta 1e-5 --json",
       .note =
           fmt::format("with the cushioned preset's K = 1 (springs ~ n) the exponent is {:.3g}: "
                       "at fixed K Eq. 20 does not grow, and neither does Eq. 21",
                       growth_fixed_K["cushioned preset (K = 1)"].get<double>())});
}

}  // namespace

// Sec. V's claims and the crossover figure, in this order (the claims table keeps it).
void section5_soft_wall(Context& ctx) {
  const Chain c = homogeneous(30, 1.0);
  const Spectrum free = spectrum(c);
  soft_wall_crossover(ctx, c, free);
  eq21_vs_eq20(ctx);
  eq20_vs_exact(ctx, c, free);
  const std::vector<Chain> chains{homogeneous(30, 1.0), cushioned(33, 0.2), random_chain(30, 1)};
  eq17(ctx, chains);
  eq19(ctx);
  zeta_squared(ctx, chains);
  soft_growth(ctx);
}

}  // namespace restitution::reproduction
