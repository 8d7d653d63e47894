// The fast path's anchor pass (fast_pass.hpp) against quad precision.
#include <gtest/gtest.h>
#include <quadmath.h>

#include <cmath>
#include <numbers>

#include "engine/fast_pass.hpp"

using namespace restitution;
using namespace restitution::engine;

// The double anchor's phases (cos_sin_dd, vectorised) against quad precision at the exact
// argument omega tau_B: homogeneous-chain frequencies at plateau intervals, and a wide range of
// both (up to omega tau_B ~ 10^8, where lanes beyond 2^24 take the long-double path, whose
// argument omega tau_B is rounded to long double).
TEST(FastPass, AnchorPhasesAreDoubleDouble) {
  if (!anchor_phases_double_double()) GTEST_SKIP() << "library built without FMA: long double";
  ModeArrays<double> modes;
  for (int j = 1; j <= 4000; ++j) {
    modes.omega.push_back(j <= 1000 ? 2 * std::sin(j * std::numbers::pi / 2002)
                                    : std::pow(10.0, -3 + 8.0 * (j - 1000) / 3000));
  }
  Anchor<double> anchor;
  double worst = 0, worst_large = 0;
  for (const double tau : {0.37, 2.2995414380376, 2.3, 7.7, 1234.5}) {
    anchor_pass(modes, anchor, tau, 0, modes.size());
    for (std::size_t j = 0; j < modes.size(); ++j) {
      const __float128 x = static_cast<__float128>(modes.omega[j]) * tau;  // exact
      const __float128 c = static_cast<__float128>(anchor.b_cos[j]) + anchor.b_cos_lo[j];
      const __float128 s = static_cast<__float128>(anchor.b_sin[j]) + anchor.b_sin_lo[j];
      const double err = std::max(static_cast<double>(fabsq(c - cosq(x))),
                                  static_cast<double>(fabsq(s - sinq(x))));
      if (modes.omega[j] * tau < 0x1p24) {
        worst = std::max(worst, err);
      } else {
        worst_large = std::max(worst_large, err / static_cast<double>(x));
      }
    }
  }
  EXPECT_LT(worst, 2e-21) << worst;              // measured 2.5e-22 (long double: ~1e-19)
  EXPECT_LT(worst_large, 2e-19) << worst_large;  // per unit argument: its long-double rounding
}
