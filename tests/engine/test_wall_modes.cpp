// The modes with a wall spring (wall_modes.hpp), a rank-one update of the free modes, against
// independent solvers.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "engine/wall_modes.hpp"
#include "restitution/errors.hpp"
#include "restitution/soft_wall.hpp"
#include "support.hpp"

using namespace restitution;
using namespace restitution::engine;
using restitution::testing::fitted_power;
using restitution::testing::jacobi_reference;
using restitution::testing::near_absolute;
using restitution::testing::near_relative;

TEST(WallModes, MatchIndependentSolvers) {
  // (n = 2 and 3: LAPACK's secular solver returns d_j - lambda only for three poles or more,
  // so one and two poles have a closed form of their own; weak and stiff walls both sides of
  // the gap.)
  for (auto [c, zeta] :
       {std::pair{homogeneous(40, 1.0), 1e-6}, std::pair{cushioned(33, 0.2), 3.0},
        std::pair{random_chain(30, 3, 0.8, 0.8), 1e4}, std::pair{homogeneous(2, 1.0), 1.0},
        std::pair{homogeneous(2, 1.0), 1e-6}, std::pair{homogeneous(2, 1.0), 1e4},
        std::pair{random_chain(2, 4, 0.5, 0.5), 0.3}, std::pair{homogeneous(3, 1.0), 1.0}}) {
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

// The well's c.m. weights: sum_j c_j^2 = 1 (c_j = e'_j . e_cm) makes V(0) = -v_c exactly.
TEST(WallModes, CmWeightsSumToOne) {
  const Chain c = cushioned(33, 0.2);
  const WallModes w(spectrum(c), 2.0);
  double sum = 0;
  for (std::size_t j = 0; j < c.size(); ++j) sum += w.overlap(j, 0) * w.overlap(j, 0);
  EXPECT_TRUE(near_absolute(sum, 1.0, 1e-14));
}
