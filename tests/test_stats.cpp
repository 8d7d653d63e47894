// Small statistics (stats.hpp) against values worked by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "restitution/stats.hpp"
#include "support.hpp"

using namespace restitution;
using restitution::testing::near_relative;

TEST(Stats, MedianOddEvenEmpty) {
  EXPECT_EQ(median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_EQ(median({}), 0.0);
}

TEST(Stats, PowerLawFitRecoversItsParameters) {
  std::vector<double> x, y;
  for (double n : {3.0, 10.0, 30.0, 100.0}) {
    x.push_back(n);
    y.push_back(0.75 * std::pow(n, -0.68));
  }
  const PowerLaw fit = fit_power_law(x, y);
  EXPECT_TRUE(near_relative(fit.A, 0.75, 1e-12));
  EXPECT_TRUE(near_relative(fit.beta, 0.68, 1e-12));
}

TEST(Stats, SpearmanOfMonotoneAndReversed) {
  const std::vector<double> x{1, 2, 3, 4, 5}, up{1, 4, 9, 16, 25}, down{5, 3, 2, 1, 0};
  EXPECT_DOUBLE_EQ(spearman(x, up), 1.0);
  EXPECT_DOUBLE_EQ(spearman(x, down), -1.0);
  EXPECT_EQ(ranks({0.3, 0.1, 0.2}), (std::vector<double>{2, 0, 1}));
}

TEST(Stats, CountsInteriorMaxima) {
  EXPECT_EQ(count_local_maxima({0, 1, 0, 2, 0}), 2);
  EXPECT_EQ(count_local_maxima({0, 1, 2, 3}), 0);  // the end is not interior
  EXPECT_EQ(count_local_maxima({0, 1, 1, 0}), 1);  // a flat top counts once
}
