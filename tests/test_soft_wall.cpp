// The exact soft walls (soft_wall.hpp, wall_modes.hpp) and the perturbation theory
// (perturbation.hpp): limits, conservation, the paper's Eqs. 17-21 and what they miss.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "restitution/errors.hpp"
#include "restitution/perturbation.hpp"
#include "restitution/soft_wall.hpp"
#include "restitution/wall_modes.hpp"
#include "support.hpp"

using namespace restitution;
using restitution::testing::fitted_power;
using restitution::testing::jacobi_reference;
using restitution::testing::near_absolute;
using restitution::testing::near_relative;

namespace {
SoftWallResult one_sided(const Chain& c, double zeta) {
  SoftWallOptions o;
  o.zeta = zeta;
  return run_soft_wall(c, spectrum(c), o);
}
}  // namespace

TEST(WallModes, MatchIndependentSolvers) {
  for (auto [c, zeta] : {std::pair{homogeneous(40, 1.0), 1e-6}, std::pair{cushioned(33, 0.2), 3.0},
                         std::pair{random_chain(30, 3, 0.8, 0.8), 1e4}}) {
    const WallModes w(spectrum(c), zeta / c.masses[0]);
    const Spectrum bidiagonal = wall_spectrum(c, zeta);
    const Spectrum lapack = wall_spectrum(c, zeta, SpectrumSolver::lapack);
    EXPECT_EQ(lapack.solver, "lapack");
    const auto ref = jacobi_reference(c, zeta);
    for (std::size_t j = 0; j < c.size(); ++j) {
      EXPECT_TRUE(near_relative(lapack.omega[j], bidiagonal.omega[j], 1e-13))
          << c.name << " j=" << j;
      EXPECT_TRUE(near_absolute(bidiagonal.g[j], static_cast<double>(ref.g[j]), 1e-13))
          << c.name << " j=" << j;
      EXPECT_TRUE(near_absolute(lapack.g[j], static_cast<double>(ref.g[j]), 1e-13))
          << c.name << " j=" << j;
      EXPECT_TRUE(near_relative(w.spectrum().omega[j], bidiagonal.omega[j], 1e-13))
          << c.name << " j=" << j;
      EXPECT_TRUE(near_relative(w.spectrum().omega[j],
                                static_cast<double>(std::sqrt(ref.lambda[j])), 1e-12))
          << c.name << " j=" << j;
      EXPECT_TRUE(near_absolute(w.spectrum().g[j], static_cast<double>(ref.g[j]), 1e-13))
          << c.name << " j=" << j;
      for (std::size_t l = j; l < c.size(); ++l) {  // the basis change is orthogonal
        double dot = 0;
        for (std::size_t k = 0; k < c.size(); ++k) dot += w.overlap(j, k) * w.overlap(l, k);
        ASSERT_TRUE(near_absolute(dot, j == l ? 1.0 : 0.0, 1e-13))
            << c.name << " " << j << "," << l;
      }
    }
  }
}

// zeta -> infinity: the one-sided wall becomes the hard wall, with eta - eta_hard ~ zeta^-1/2
// (the contact lasts ~ pi sqrt(m / zeta)). Measured, homogeneous n = 30: 2.4e-3 at zeta = 1e4 k,
// 2.4e-4 at 1e6 k.
TEST(SoftWall, StiffLimitIsTheHardWall) {
  const Chain c = homogeneous(30, 1.0);
  const HardWallResult hard = run_hard_wall(c, spectrum(c));
  std::vector<double> zetas, gaps;
  for (double zeta : {1e3, 1e4, 1e5, 1e6}) {
    const SoftWallResult soft = one_sided(c, zeta);
    EXPECT_EQ(soft.contacts, hard.collisions) << zeta;
    zetas.push_back(zeta);
    gaps.push_back(std::abs(soft.eta - hard.eta));
  }
  EXPECT_LT(gaps[1], 3e-3);
  EXPECT_LT(gaps[3], 3e-4);
  EXPECT_NEAR(fitted_power(zetas, gaps), -0.5, 0.1);
}

TEST(SoftWall, ConservesEnergy) {
  for (auto [c, zeta] :
       {std::pair{homogeneous(200, 1.0), 1e-3}, std::pair{cushioned(101, 0.2), 5.0},
        std::pair{random_chain(64, 5, 0.5, 0.5), 300.0}, std::pair{homogeneous(100, 1.0), 1e4}}) {
    const SoftWallResult r = one_sided(c, zeta);
    EXPECT_LT(r.energy_error, 1e-12) << c.name << " zeta " << zeta;
    EXPECT_EQ(r.stop_reason, StopReason::receded);
    EXPECT_TRUE(near_relative(r.inelasticity, 1.0 - r.eta, 1e-10)) << c.name;  // 1 - eta both ways
  }
  // The well: sum_j c_j^2 = 1 makes V(0) = -v_c exactly.
  const Chain c = cushioned(33, 0.2);
  const WallModes w(spectrum(c), 2.0);
  double sum = 0;
  for (std::size_t j = 0; j < c.size(); ++j) sum += w.overlap(j, 0) * w.overlap(j, 0);
  EXPECT_TRUE(near_absolute(sum, 1.0, 1e-14));
}

// zeta -> 0: 1 - eta ~ zeta^2 for both models, fitted over 3 decades. Each value carries the
// phases cos(omega'_j t_half), so it is averaged over a short zeta window first.
TEST(SoftWall, AdiabaticLimitIsQuadratic) {
  for (const Chain& c : {homogeneous(30, 1.0), cushioned(33, 0.2)}) {
    const Spectrum free = spectrum(c);
    std::vector<double> zetas, well, wall;
    for (double z0 : {1e-6, 1e-5, 1e-4, 1e-3}) {
      const double base = z0 / static_cast<double>(c.size());
      double sum_well = 0, sum_wall = 0;
      const int samples = 16;
      for (int i = 0; i < samples; ++i) {
        const double zeta = base * (1.0 + 0.5 * i / samples);
        sum_well += run_harmonic_well(c, free, zeta).inelasticity;
        SoftWallOptions o;
        o.zeta = zeta;
        sum_wall += run_soft_wall(c, free, o).inelasticity;
      }
      zetas.push_back(base);
      well.push_back(sum_well / samples);
      wall.push_back(sum_wall / samples);
    }
    EXPECT_NEAR(fitted_power(zetas, well), 2.0, 0.05) << c.name;
    EXPECT_NEAR(fitted_power(zetas, wall), 2.0, 0.05) << c.name;
  }
}

// Eq. 20 is evaluated from the spectrum; here against the static identity sum g^2/omega^4 =
// |D^+ e_1|^2 (no spectrum), and against a long-double Jacobi spectrum.
TEST(Perturbation, Eq20FromTheSpectrumMatchesIndependentSums) {
  for (const Chain& c : {homogeneous(25, 2.0), random_chain(20, 4, 0.7, 0.6), cushioned(33, 0.1)}) {
    const double zeta = 1e-3;
    const double eq20 = perturbative_inelasticity(c, spectrum(c), zeta);
    EXPECT_TRUE(near_relative(eq20, perturbative_inelasticity_static(c, zeta), 1e-12)) << c.name;
    const auto ref = jacobi_reference(c);
    long double sum = 0;
    for (std::size_t j = 1; j < c.size(); ++j)
      sum += ref.g[j] * ref.g[j] / (ref.lambda[j] * ref.lambda[j]);
    const double direct = static_cast<double>(zeta * zeta / (c.masses[0] * c.total_mass()) * sum);
    EXPECT_TRUE(near_relative(eq20, direct, 1e-10)) << c.name;
  }
}

// Eq. 21 as printed is the sum sum_q 1/q^4 replaced by the integral from q = 1: Eq. 20 / Eq. 21
// -> (pi^4 / 90) / (1/3) = pi^4 / 30 = 3.24697 (measured 3.2065 at n = 10, 3.246970 from n = 3000).
TEST(Perturbation, Eq21UnderestimatesEq20ByPi4Over30) {
  const double limit = std::pow(std::numbers::pi, 4) / 30.0;
  for (std::size_t n : {1000u, 100000u}) {
    const Chain c = homogeneous(n, 1.0);
    const double zeta = 1e-3 / static_cast<double>(n);
    const double ratio = perturbative_inelasticity(c, closed_form_spectrum(c), zeta) /
                         asymptotic_inelasticity(n, 1.0, zeta);
    EXPECT_NEAR(ratio, limit, 1e-4) << n;
  }
  const Chain small = homogeneous(10, 1.0);
  EXPECT_NEAR(perturbative_inelasticity(small, closed_form_spectrum(small), 1e-4) /
                  asymptotic_inelasticity(10, 1.0, 1e-4),
              3.2065, 1e-3);
}

// Eq. 17 is first order: its error in (omega'_j)^2 falls like zeta^2 (so the relative error of
// the lowest mode, whose omega'_1^2 = zeta / M is itself O(zeta), falls like zeta).
TEST(Perturbation, Eq17IsFirstOrder) {
  const Chain c = random_chain(20, 9, 0.5, 0.5);
  const Spectrum free = spectrum(c);
  std::vector<double> zetas, errors, lowest;
  for (double zeta : {1e-5, 1e-4, 1e-3}) {
    const std::vector<double> first = first_order_frequencies(c, free, zeta);
    const Spectrum exact = wall_spectrum(c, zeta);
    EXPECT_TRUE(near_relative(first[0], std::sqrt(zeta / c.total_mass()), 1e-14));
    double worst = 0;
    for (std::size_t j = 0; j < c.size(); ++j) {
      worst = std::max(worst, std::abs(first[j] * first[j] - exact.omega[j] * exact.omega[j]));
    }
    zetas.push_back(zeta);
    errors.push_back(worst);
    lowest.push_back(std::abs(first[0] / exact.omega[0] - 1));
  }
  EXPECT_NEAR(fitted_power(zetas, errors), 2.0, 0.1);
  EXPECT_NEAR(fitted_power(zetas, lowest), 1.0, 0.1);
}

// What Eq. 20 leaves out: the lowest mode of K' is not pure c.m. motion (its internal part has
// the same weight, sum_{j>=2} c_j^2, as all other modes' c.m. parts). The exact inelasticity is
// 1 - eta = 2 sum_{j>=2} c_j^2 (1 + cos phi_j) + ..., twice Eq. 20 on average over the phases
// phi_j = pi omega'_j / omega'_1 (measured 1.93 .. 2.04 over zeta windows, n = 30).
TEST(Perturbation, ExactInelasticityIsTwiceEq20OnAverage) {
  const Chain c = homogeneous(30, 1.0);
  const Spectrum free = spectrum(c);
  double ratio = 0;
  const int samples = 200;
  for (int i = 0; i < samples; ++i) {
    const double zeta = 1e-5 * (1.0 + 0.5 * i / samples);
    ratio +=
        run_harmonic_well(c, free, zeta).inelasticity / perturbative_inelasticity(c, free, zeta);
  }
  EXPECT_NEAR(ratio / samples, 2.0, 0.1);
}

TEST(SoftWall, BadInputNamesTheField) {
  const Chain c = homogeneous(5);
  SoftWallOptions o;
  EXPECT_THROW(run_soft_wall(c, spectrum(c), o), InputError);  // zeta = 0
  EXPECT_THROW(run_harmonic_well(c, spectrum(c), -1.0), InputError);
  EXPECT_THROW(perturbative_inelasticity(c, spectrum(c), std::nan("")), InputError);
}
