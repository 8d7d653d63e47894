#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "engine/fast_pass.hpp"
#include "restitution/errors.hpp"
#include "restitution/spectrum.hpp"
#include "support.hpp"

using namespace restitution;
using restitution::testing::jacobi_reference;
using restitution::testing::near_absolute;
using restitution::testing::near_relative;
using restitution::testing::Reference;

TEST(Spectrum, ClosedFormTwoParticles) {
  const Spectrum s = closed_form_spectrum(homogeneous(2, 3.0));
  EXPECT_EQ(s.omega[0], 0.0);
  EXPECT_TRUE(near_relative(s.omega[1], std::sqrt(6.0), 1e-15));  // omega = sqrt(2k)
  EXPECT_TRUE(near_relative(s.g[0], std::sqrt(0.5), 1e-15));
  EXPECT_TRUE(near_relative(s.g[1], std::sqrt(0.5), 1e-15));
}

// The closed form in double-double (spectrum.cpp): omega_j and g_j within ~1 ulp of the values
// in long double, where sin and cos of (pi/2)(q/n) are accurate to ~1e-19 (g_j as the sine of
// the complementary angle: the cosine near pi/2 would lose digits). The old libm formula, which
// rounded the angle first, was off by up to 612 ulp in g_j at n = 1000 and 74000 ulp (8e-12) at
// n = 10^5, at the top of the band where g_j is small.
TEST(Spectrum, ClosedFormIsCorrectlyRoundedToAnUlp) {
  if (!engine::anchor_phases_double_double())
    GTEST_SKIP() << "library built without FMA: libm formula";
  for (const std::size_t n : {3, 1000, 1001, 4096}) {
    for (const double k : {1.0, 2.5}) {
      const Spectrum s = closed_form_spectrum(homogeneous(n, k));
      double worst_omega = 0, worst_g = 0;
      for (std::size_t q = 1; q < n; ++q) {
        const long double quarter = std::numbers::pi_v<long double> / 2;
        const long double w = 2 * std::sqrt(static_cast<long double>(k)) *
                              std::sin(quarter * (static_cast<long double>(q) / n));
        const long double g =
            std::sqrt(2.0L / n) * std::sin(quarter * (static_cast<long double>(n - q) / n));
        const auto ulps = [](double x, long double ref) {
          const double r = static_cast<double>(ref);
          return static_cast<double>(std::abs(x - ref) / (std::nextafter(r, 2 * r) - r));
        };
        worst_omega = std::max(worst_omega, ulps(s.omega[q], w));
        worst_g = std::max(worst_g, ulps(s.g[q], g));
      }
      // omega: sin correctly rounded, times the rounded 2 sqrt(k); g: sqrt(2/n) rounds twice.
      EXPECT_LT(worst_omega, k == 1.0 ? 0.51 : 1.1) << n << " " << k;
      EXPECT_LT(worst_g, 1.5) << n << " " << k;
    }
  }
}

TEST(Spectrum, ClosedFormRejectsInhomogeneousChains) {
  EXPECT_THROW(closed_form_spectrum(cushioned(9, 0.5)), InputError);
  EXPECT_EQ(spectrum(cushioned(9, 0.5)).solver, "general");
  EXPECT_EQ(spectrum(homogeneous(9)).solver, "closed-form");
}

// The general solver's acceptance criterion: against the closed form, every omega_j to 1e-12
// and every g_j to 1e-10 relative (the full n = 10^5 is in `make bench`). Near the top of the band
// g_j ~ n^-3/2 is the sensitive one: one ulp of lambda_j moves the plain -1/gamma' by 1e-3 at
// n = 10^4; the pole fit and the long-double sweep of sturm_laguerre.cpp keep it (measured:
// n = 2000 worst g 1.4e-13, n = 20000 worst g 2.3e-12, omega <= 1e-15).
TEST(Spectrum, GeneralMatchesClosedFormHomogeneous) {
  for (const std::size_t n : {2, 3, 2000, 20000}) {
    const Chain c = homogeneous(n, 1.7);
    const Spectrum exact = closed_form_spectrum(c), general = general_spectrum(c);
    ASSERT_EQ(general.size(), n);
    EXPECT_EQ(general.omega[0], 0.0);
    double worst_omega = 0, worst_g = 0;
    for (std::size_t j = 1; j < n; ++j) {
      worst_omega = std::max(worst_omega, std::abs(general.omega[j] / exact.omega[j] - 1));
      worst_g = std::max(worst_g, std::abs(general.g[j] / exact.g[j] - 1));
    }
    EXPECT_LT(worst_omega, 1e-12) << n;
    EXPECT_LT(worst_g, n < 10000 ? 1e-12 : 1e-10) << n;
    EXPECT_LT(std::abs(general.completeness_error), 1e-13) << n;
    EXPECT_EQ(general.twisted_weights, 0u) << n;
    RecordProperty("worst_g_rel_" + std::to_string(n), std::to_string(worst_g));
  }
}

// The two general solvers are independent (Laguerre on pivot sweeps with a pole fit; LAPACK's
// dqds and dlar1v): on a disordered chain they agree where both are accurate (omega measured
// 5e-14 apart at n = 20000; here n = 1500).
TEST(Spectrum, GeneralAgreesWithLapack) {
  for (const Chain& c : {random_chain(1500, 1, 0.3, 0.3), cushioned(1001, 0.2)}) {
    const Spectrum a = general_spectrum(c), b = lapack_spectrum(c);
    EXPECT_EQ(b.solver, "lapack");
    for (std::size_t j = 1; j < c.size(); ++j) {
      EXPECT_TRUE(near_relative(a.omega[j], b.omega[j], 1e-13)) << c.name << " j=" << j;
      if (b.g[j] > 1e-6) {
        EXPECT_TRUE(near_relative(a.g[j], b.g[j], 1e-9)) << c.name << " j=" << j;
      } else {
        EXPECT_TRUE(near_absolute(a.g[j], b.g[j], 1e-14)) << c.name << " j=" << j;
      }
    }
  }
}

// Chains a user might write down: masses and springs log-uniform over up to 12 decades each,
// n up to 600. The two independent solvers must agree (a scratch run of 610 such chains up to
// n = 3000 found omega_j within 2.6e-14 and g_j > 1e-6 within 2e-9, never a disagreement).
TEST(Spectrum, GeneralAgreesWithLapackOnWideRandomChains) {
  std::mt19937_64 rng(20261215);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 60; ++trial) {
    const std::size_t n = 2 + rng() % 600;
    const double mass_decades = static_cast<double>(rng() % 7),
                 spring_decades = static_cast<double>(rng() % 7);
    Chain c;
    c.masses.resize(n);
    c.springs.resize(n - 1);
    for (double& m : c.masses) m = std::pow(10.0, mass_decades * u(rng));
    for (double& k : c.springs) k = std::pow(10.0, spring_decades * u(rng));
    c.name = "wide random " + std::to_string(trial);
    const Spectrum a = general_spectrum(c), b = lapack_spectrum(c);
    for (std::size_t j = 1; j < n; ++j) {
      ASSERT_TRUE(near_relative(a.omega[j], b.omega[j], 1e-12)) << c.name << " j=" << j;
      if (b.g[j] > 1e-6) {
        ASSERT_TRUE(near_relative(a.g[j], b.g[j], 1e-7)) << c.name << " j=" << j;
      }
    }
  }
}

// Modes localised far from particle 1 (strong disorder) or evanescent in its half (cushioned,
// above the weak springs' band) have exponentially small g_j, beyond the pole fit: the general
// solver takes them from the twisted factorisation. Against LAPACK's dlar1v, relative: measured
// 3.1e-13 (g down to 8e-41) and 5.9e-13 (g down to 1e-47).
TEST(Spectrum, GeneralGivesTinyComponentsToRelativeAccuracy) {
  for (const Chain& c : {random_chain(60, 3, 0.9, 0.9), cushioned(301, 0.05)}) {
    const Spectrum a = general_spectrum(c), b = lapack_spectrum(c);
    EXPECT_GT(a.twisted_weights, 10u) << c.name;
    std::size_t tiny = 0;
    for (std::size_t j = 1; j < c.size(); ++j) {
      if (b.g[j] < 1e-8 && b.g[j] > 1e-290) {
        ++tiny;
        EXPECT_TRUE(near_relative(a.g[j], b.g[j], 1e-10)) << c.name << " j=" << j;
      }
    }
    EXPECT_GT(tiny, 10u) << c.name;
  }
}

TEST(Spectrum, ClosedFormMatchesIndependentReference) {
  const Chain c = homogeneous(40, 2.0);
  const Spectrum s = closed_form_spectrum(c);
  const Reference r = jacobi_reference(c);
  for (std::size_t j = 1; j < c.size(); ++j) {
    EXPECT_TRUE(near_relative(s.omega[j], static_cast<double>(std::sqrt(r.lambda[j])), 1e-14)) << j;
    EXPECT_TRUE(near_relative(s.g[j], static_cast<double>(r.g[j]), 1e-13)) << j;
  }
}

// Unequal masses and springs: the general solver against long-double Jacobi, in relative terms.
TEST(Spectrum, GeneralMatchesIndependentReferenceForAnyChain) {
  for (const Chain& c :
       {random_chain(60, 3, 0.9, 0.9), cushioned(41, 0.05), random_chain(25, 8, 0.5, 0.0)}) {
    const Spectrum s = general_spectrum(c);
    const Reference r = jacobi_reference(c);
    EXPECT_TRUE(near_relative(s.g[0], std::sqrt(c.masses[0] / c.total_mass()), 1e-15));
    for (std::size_t j = 1; j < c.size(); ++j) {
      EXPECT_TRUE(near_relative(s.omega[j], static_cast<double>(std::sqrt(r.lambda[j])), 1e-12))
          << c.name << " j=" << j;
      if (r.g[j] > 1e-8) {
        EXPECT_TRUE(near_relative(s.g[j], static_cast<double>(r.g[j]), 1e-10))
            << c.name << " j=" << j;
      } else {
        EXPECT_TRUE(near_absolute(s.g[j], static_cast<double>(r.g[j]), 1e-15))
            << c.name << " j=" << j;
      }
    }
  }
}

TEST(Spectrum, NormalModesAreOrthonormalAndMatchSpectrum) {
  const Chain c = random_chain(30, 5, 0.6, 0.4);
  const NormalModes m = normal_modes(c);
  const Spectrum s = general_spectrum(c);
  for (std::size_t j = 0; j < c.size(); ++j) {
    EXPECT_GE(m.component(0, j), 0.0);
    EXPECT_TRUE(near_absolute(m.component(0, j), s.g[j], 1e-13)) << j;
    for (std::size_t k = j; k < c.size(); ++k) {
      double dot = 0;
      for (std::size_t i = 0; i < c.size(); ++i) dot += m.component(i, j) * m.component(i, k);
      EXPECT_TRUE(near_absolute(dot, j == k ? 1.0 : 0.0, 1e-13)) << j << "," << k;
    }
  }
  EXPECT_THROW(normal_modes(homogeneous(max_normal_modes_size + 1)), InputError);
}
