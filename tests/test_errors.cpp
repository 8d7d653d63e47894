// InputError and the shared checks (errors.hpp).
#include <gtest/gtest.h>

#include <limits>

#include "restitution/errors.hpp"

using namespace restitution;

TEST(Errors, InputErrorNamesItsField) {
  const InputError e("--zeta", "must be positive");
  EXPECT_EQ(e.field(), "--zeta");
  EXPECT_STREQ(e.what(), "--zeta: must be positive");
  EXPECT_EQ(e.message(), "must be positive");
}

TEST(Errors, RequirePositiveRejectsZeroNegativeInfiniteNan) {
  EXPECT_NO_THROW(require_positive(1e-300, "x"));
  EXPECT_NO_THROW(require_positive(1e300, "x"));
  for (double bad : {0.0, -1.0, std::numeric_limits<double>::infinity(),
                     std::numeric_limits<double>::quiet_NaN()}) {
    try {
      require_positive(bad, "velocity");
      ADD_FAILURE() << bad << " accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "velocity");
      EXPECT_NE(std::string(e.what()).find("positive and finite, got " + format_number(bad)),
                std::string::npos)
          << e.what();
    }
  }
}

TEST(Errors, FormatNumberIsShortestRoundTrip) {
  EXPECT_EQ(format_number(0.1), "0.1");
  EXPECT_EQ(format_number(1e-300), "1e-300");
  EXPECT_EQ(format_number(-2.5), "-2.5");
}
