#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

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

TEST(Spectrum, ClosedFormRejectsInhomogeneousChains) {
  EXPECT_THROW(closed_form_spectrum(cushioned(9, 0.5)), InputError);
  EXPECT_EQ(spectrum(cushioned(9, 0.5)).solver, "general");
  EXPECT_EQ(spectrum(homogeneous(9)).solver, "closed-form");
}

// The acceptance: the general solver against the closed form, n = 2000, every omega_j
// to 1e-12 relative. The lowest modes carry the physics, so their g_j must be as good; near the
// top of the band g_j is limited by the relative gap (eps / relgap ~ 5e-10 here, measured).
TEST(Spectrum, GeneralMatchesClosedFormHomogeneous) {
  const std::size_t n = 2000;
  const Chain c = homogeneous(n, 1.7);
  const Spectrum exact = closed_form_spectrum(c), general = general_spectrum(c);
  ASSERT_EQ(general.size(), n);
  EXPECT_EQ(general.omega[0], 0.0);
  double worst_omega = 0, worst_g_low = 0, worst_g = 0;
  for (std::size_t j = 1; j < n; ++j) {
    worst_omega = std::max(worst_omega, std::abs(general.omega[j] / exact.omega[j] - 1));
    const double rel_g = std::abs(general.g[j] / exact.g[j] - 1);
    worst_g = std::max(worst_g, rel_g);
    if (j < n / 2) worst_g_low = std::max(worst_g_low, rel_g);
  }
  EXPECT_LT(worst_omega, 1e-12);
  EXPECT_LT(worst_g_low, 1e-11);
  EXPECT_LT(worst_g, 1e-8);
  EXPECT_LT(std::abs(general.completeness_error), 1e-13);
  RecordProperty("worst_omega_rel", std::to_string(worst_omega));
  RecordProperty("worst_g_rel", std::to_string(worst_g));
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
