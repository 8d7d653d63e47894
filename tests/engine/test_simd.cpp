// The SIMD primitives of the fused pass (simd.hpp).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include "engine/simd.hpp"

using namespace restitution::engine;

// The fused pass's block epilogue (lane_sums8): lane i of the result is v[i]'s lane
// sum, bit for bit in the stated order ((x0 + x4) + (x2 + x6)) + ((x1 + x5) + (x3 + x7)).
TEST(Simd, LaneSumsOfEightVectorsAddInTheirFixedOrder) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    std::array<Vec8, 8> v;
    for (auto& x : v)
      for (int k = 0; k < 8; ++k) x[k] = value(rng) * std::ldexp(1.0, trial % 40 - 20);
    Vec8 sums;
    lane_sums8<Vec8>(v, sums);
    for (int i = 0; i < 8; ++i) {
      const Vec8 x = v[i];
      const double expected = ((x[0] + x[4]) + (x[2] + x[6])) + ((x[1] + x[5]) + (x[3] + x[7]));
      EXPECT_EQ(sums[i], expected) << "trial " << trial << " lane " << i;
    }
  }
}
