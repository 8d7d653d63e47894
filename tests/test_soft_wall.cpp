// The exact soft walls (soft_wall.hpp): the stiff limit is the hard wall, energy is conserved,
// the adiabatic limit is quadratic in zeta, bad input names the field.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "restitution/errors.hpp"
#include "restitution/hard_wall.hpp"
#include "restitution/perturbation.hpp"
#include "restitution/soft_wall.hpp"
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
  return soft_wall(c, spectrum(c), o);
}
}  // namespace
// zeta -> infinity: the one-sided wall becomes the hard wall, with eta - eta_hard ~ zeta^-1/2
// (the contact lasts ~ pi sqrt(m / zeta)). Measured, homogeneous n = 30: 2.4e-3 at zeta = 1e4 k,
// 2.4e-4 at 1e6 k.
TEST(SoftWall, StiffLimitIsTheHardWall) {
  const Chain c = homogeneous(30, 1.0);
  const HardWallResult hard = hard_wall(c, spectrum(c));
  std::vector<double> zetas, gaps;
  for (double zeta : {1e3, 1e4, 1e5, 1e6}) {
    const SoftWallResult soft = one_sided(c, zeta);
    EXPECT_EQ(soft.collisions, hard.collisions) << zeta;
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
        std::pair{random_chain(64, 5, 0.5, 0.5), 300.0}, std::pair{homogeneous(100, 1.0), 1e4},
        std::pair{homogeneous(2, 1.0), 1.0}, std::pair{homogeneous(2, 1.0), 10.0},
        std::pair{homogeneous(3, 1.0), 1.0}}) {
    const SoftWallResult r = one_sided(c, zeta);
    EXPECT_LT(r.energy_error, 1e-12) << c.name << " zeta " << zeta;
    EXPECT_EQ(r.stop_reason, StopReason::receded);
    EXPECT_TRUE(near_relative(r.inelasticity, 1.0 - r.eta, 1e-10)) << c.name;  // 1 - eta both ways
  }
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
        sum_well += harmonic_well(c, free, zeta).inelasticity;
        SoftWallOptions o;
        o.zeta = zeta;
        sum_wall += soft_wall(c, free, o).inelasticity;
      }
      zetas.push_back(base);
      well.push_back(sum_well / samples);
      wall.push_back(sum_wall / samples);
    }
    EXPECT_NEAR(fitted_power(zetas, well), 2.0, 0.05) << c.name;
    EXPECT_NEAR(fitted_power(zetas, wall), 2.0, 0.05) << c.name;
  }
}

TEST(SoftWall, BadInputNamesTheField) {
  const Chain c = homogeneous(5);
  SoftWallOptions o;
  EXPECT_THROW(soft_wall(c, spectrum(c), o), InputError);  // zeta = 0
  EXPECT_THROW(harmonic_well(c, spectrum(c), -1.0), InputError);
  EXPECT_THROW(perturbative_inelasticity(c, spectrum(c), std::nan("")), InputError);
}
