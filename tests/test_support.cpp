// The helpers must be able to fail: each is shown both a passing and a failing case.
#include <cmath>
#include <limits>

#include "support.hpp"

using restitution::testing::fitted_power;
using restitution::testing::near_absolute;
using restitution::testing::near_relative;

TEST(Support, NearRelativeAcceptsAndRejects) {
  EXPECT_TRUE(near_relative(1.0 + 1e-13, 1.0, 1e-12));
  EXPECT_FALSE(near_relative(1.0 + 1e-11, 1.0, 1e-12));
  EXPECT_FALSE(near_relative(-1.0, 1.0, 0.5));  // a wrong sign fails
  EXPECT_FALSE(near_relative(std::nan(""), 1.0, 1.0));
  EXPECT_FALSE(near_relative(1.0, 0.0, 1e-3));  // no relative tolerance around zero
}

TEST(Support, NearAbsoluteAcceptsAndRejects) {
  EXPECT_TRUE(near_absolute(1e-13, 0.0, 1e-12));
  EXPECT_FALSE(near_absolute(2e-12, 0.0, 1e-12));
  EXPECT_FALSE(near_absolute(std::numeric_limits<double>::quiet_NaN(), 0.0, 1e9));
}

TEST(Support, FailureMessageShowsBothNumbers) {
  const auto result = near_relative(2.5, 2.0, 1e-3);
  const std::string text = result.message();
  EXPECT_NE(text.find("2.5"), std::string::npos) << text;
  EXPECT_NE(text.find("expected 2"), std::string::npos) << text;
}

TEST(Support, FittedPowerRecoversExponent) {
  std::vector<double> x, y;
  for (double v : {1.0, 2.0, 4.0, 8.0}) {
    x.push_back(v);
    y.push_back(3.0 * std::pow(v, -0.7));
  }
  EXPECT_TRUE(near_absolute(fitted_power(x, y), -0.7, 1e-12));
  EXPECT_FALSE(near_absolute(fitted_power(x, y), -1.0, 1e-3));
}
