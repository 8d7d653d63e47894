// The paper's perturbation theory (perturbation.hpp): Eqs. 17, 20 and 21 against independent
// sums and the exact harmonic well, and what they miss.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "restitution/errors.hpp"
#include "restitution/perturbation.hpp"
#include "restitution/soft_wall.hpp"
#include "support.hpp"

using namespace restitution;
using restitution::testing::fitted_power;
using restitution::testing::jacobi_reference;
using restitution::testing::near_absolute;
using restitution::testing::near_relative;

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
    ratio += harmonic_well(c, free, zeta).inelasticity / perturbative_inelasticity(c, free, zeta);
  }
  EXPECT_NEAR(ratio / samples, 2.0, 0.1);
}
