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
  // The unweighted fit of an exact law finds it too, with no scatter to give it an error.
  const PowerLaw direct = fit_power_law_nonlinear(x, y);
  EXPECT_TRUE(near_relative(direct.A, 0.75, 1e-12));
  EXPECT_TRUE(near_relative(direct.beta, 0.68, 1e-12));
  EXPECT_LT(direct.beta_error, 1e-12);
}

// Reference values from numpy's lstsq (log-log) and scipy's curve_fit (unweighted; xtol = ftol = gtol = 1e-15), which
// report the same standard errors: s^2 (J^T J)^-1 with s^2 = RSS / (points - 2).
TEST(Stats, PowerLawFitsAndTheirStandardErrorsMatchScipy) {
  const std::vector<double> x{1, 2, 3, 4, 5}, y{1.0, 0.6, 0.35, 0.3, 0.2};
  const PowerLaw log_log = fit_power_law(x, y);
  EXPECT_TRUE(near_relative(log_log.A, 1.0627243377133682, 1e-12));
  EXPECT_TRUE(near_relative(log_log.beta, 0.9771791620550646, 1e-12));
  EXPECT_TRUE(near_relative(log_log.A_error, 0.09887607257938573, 1e-10));
  EXPECT_TRUE(near_relative(log_log.beta_error, 0.08355589511810073, 1e-10));
  const PowerLaw direct = fit_power_law_nonlinear(x, y);
  EXPECT_TRUE(near_relative(direct.A, 1.01464568713, 1e-9));
  EXPECT_TRUE(near_relative(direct.beta, 0.902241106118, 1e-9));
  EXPECT_TRUE(near_relative(direct.A_error, 0.04232963, 1e-6));
  EXPECT_TRUE(near_relative(direct.beta_error, 0.06710594, 1e-6));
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

TEST(Stats, QuantileIsLinearBetweenOrderStatistics) {
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 0.0), 1);
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 1.0), 4);
  EXPECT_DOUBLE_EQ(quantile({4, 1, 3, 2}, 0.25), 1.75);  // h = 0.75
  EXPECT_DOUBLE_EQ(quantile({7}, 0.3), 7);
  EXPECT_TRUE(std::isnan(quantile({}, 0.5)));
}

TEST(Stats, SummaryOfTwoValuesAndOfOne) {
  const Summary two = summarize({1, 3});
  EXPECT_EQ(two.count, 2u);
  EXPECT_DOUBLE_EQ(two.mean, 2);
  EXPECT_DOUBLE_EQ(two.std, std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(two.sem, 1);
  EXPECT_DOUBLE_EQ(two.q05, 1.1);
  const Summary one = summarize({5});
  EXPECT_TRUE(std::isnan(one.std));
  EXPECT_DOUBLE_EQ(one.q95, 5);
  // A narrow spread about a large mean: the two-pass variance keeps it.
  const Summary narrow = summarize({1e9 + 1, 1e9 + 2, 1e9 + 3});
  EXPECT_DOUBLE_EQ(narrow.std, 1);
}
