// The engine's own cos and sin (accurate_trig.hpp) against the C library's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "engine/accurate_trig.hpp"

using namespace restitution::engine;

// The anchor pass's own long-double cos and sin (accurate_trig.hpp) against the C library's, over
// the arguments omega tau_B it meets (0 to beyond 10^6 for long flights of stiff chains).
TEST(AccurateTrig, LongDoubleCosSinMatchLibm) {
  long double worst = 0;
  for (int i = 0; i <= 200000; ++i) {
    const long double x = i < 100000 ? i * 1e-4L : std::pow(10.0L, (i - 100000) * 6e-5L);
    long double c, s;
    cos_sin_long(x, c, s);
    worst = std::max({worst, std::abs(c - std::cos(x)), std::abs(s - std::sin(x))});
  }
  EXPECT_LT(worst, 4e-19L) << static_cast<double>(worst);  // measured: 1.08e-19, one ulp
}
