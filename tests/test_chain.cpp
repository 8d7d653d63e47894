#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "restitution/chain.hpp"
#include "restitution/errors.hpp"
#include "support.hpp"

using namespace restitution;
using restitution::testing::near_relative;

TEST(Chain, HomogeneousPreset) {
  const Chain c = homogeneous(9, 8.0);
  ASSERT_EQ(c.size(), 9u);
  ASSERT_EQ(c.springs.size(), 8u);
  EXPECT_TRUE(c.homogeneous());
  EXPECT_TRUE(near_relative(series_stiffness(c), 1.0, 1e-15));  // the paper's n = 9, k = 8: K = 1
  EXPECT_DOUBLE_EQ(c.total_mass(), 9.0);
}

TEST(Chain, CushionedIsNormalisedWithWeakFrontHalf) {
  for (std::size_t n : {2u, 3u, 10u, 33u, 34u, 1001u}) {
    for (double ratio : {0.05, 0.2, 0.5, 1.0}) {
      const Chain c = cushioned(n, ratio);
      const std::size_t weak = (n - 1) / 2;
      EXPECT_TRUE(near_relative(series_stiffness(c), 1.0, 1e-13))
          << "n=" << n << " ratio=" << ratio;
      for (std::size_t i = 0; i < n - 1; ++i) {
        const double expected_ratio = i < weak ? ratio : 1.0;
        EXPECT_TRUE(near_relative(c.springs[i] / c.springs.back(), expected_ratio, 1e-14)) << i;
      }
    }
  }
  // Paper Sec. IV for an even number of springs: 1/k_w + 1/k_s = 2/(n-1).
  const Chain c = cushioned(33, 0.2);
  EXPECT_TRUE(near_relative(1.0 / c.springs.front() + 1.0 / c.springs.back(), 2.0 / 32.0, 1e-14));
  EXPECT_TRUE(near_relative(c.springs.front(), 19.2, 1e-14));
  EXPECT_TRUE(near_relative(c.springs.back(), 96.0, 1e-14));
}

TEST(Chain, RandomIsReproducibleAndInRange) {
  const Chain a = random_chain(50, 42, 0.5, 0.3), b = random_chain(50, 42, 0.5, 0.3);
  EXPECT_EQ(a.springs, b.springs);
  EXPECT_EQ(a.masses, b.masses);
  const Chain c = random_chain(50, 43, 0.5, 0.3);
  EXPECT_NE(a.springs, c.springs);
  for (double k : a.springs) {
    EXPECT_GE(k, 0.5);
    EXPECT_LT(k, 1.5);
  }
  for (double m : a.masses) {
    EXPECT_GE(m, 0.7);
    EXPECT_LT(m, 1.3);
  }
  // The springs of a seed do not depend on the mass spread.
  EXPECT_EQ(random_chain(50, 42, 0.5, 0.0).springs, a.springs);
  EXPECT_FALSE(a.equal_masses());
}

TEST(Chain, BadPresetArgumentsNameTheField) {
  auto field_of = [](auto&& make) {
    try {
      make();
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("no error");
  };
  EXPECT_EQ(field_of([] { homogeneous(1); }), "n");
  EXPECT_EQ(field_of([] { homogeneous(5, 0.0); }), "k");
  EXPECT_EQ(field_of([] { homogeneous(5, std::numeric_limits<double>::infinity()); }), "k");
  EXPECT_EQ(field_of([] { cushioned(5, 0.0); }), "ratio");
  EXPECT_EQ(field_of([] { cushioned(5, 1.5); }), "ratio");
  EXPECT_EQ(field_of([] { cushioned(5, std::nan("")); }), "ratio");
  EXPECT_EQ(field_of([] { random_chain(5, 1, 1.0); }), "spread");
  EXPECT_EQ(field_of([] { random_chain(5, 1, 0.5, -0.1); }), "mass_spread");
}

TEST(Chain, ValidateRejectsBadChains) {
  Chain c = homogeneous(4);
  c.springs[2] = -1.0;
  EXPECT_THROW(validate(c), InputError);
  c = homogeneous(4);
  c.masses[0] = std::nan("");
  EXPECT_THROW(validate(c), InputError);
  c = homogeneous(4);
  c.springs.pop_back();
  EXPECT_THROW(validate(c), InputError);
  c = homogeneous(4);
  c.spacing = 0.0;
  EXPECT_THROW(validate(c), InputError);
  EXPECT_NO_THROW(validate(homogeneous(4)));
}
