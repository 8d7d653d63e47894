// The claims table's checks (src/reproduce/rules.hpp): each test against values worked by hand,
// NaN never agreeing, and a malformed check refused rather than read as a verdict.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "reproduce/rules.hpp"

using namespace restitution::reproduction;
using json = nlohmann::json;

TEST(Rules, EachTestAgainstHandWorkedValues) {
  EXPECT_EQ(judge(check::within(2.0, 0.1), 2.09), "agrees");
  EXPECT_EQ(judge(check::within(2.0, 0.1), 2.11), "disagrees");
  EXPECT_EQ(judge(check::within_relative(1.5, 0.1), 1.64), "agrees");
  EXPECT_EQ(judge(check::within_relative(1.5, 0.1), 2.1), "disagrees");
  const json fit = {{"value", 0.643}, {"error", 0.02}};
  EXPECT_EQ(judge(check::within_errors(0.68, 2, "value", "error"), fit), "agrees");
  EXPECT_EQ(judge(check::within_errors(0.70, 2, "value", "error"), fit), "disagrees");
  EXPECT_EQ(judge(check::at_least(0.5), 0.5), "agrees");
  EXPECT_EQ(judge(check::above(0.5), 0.5), "disagrees");
  EXPECT_EQ(judge(check::at_most(5e-4), 5e-4), "agrees");
  EXPECT_EQ(judge(check::below(1.0), 1.0), "disagrees");
  EXPECT_EQ(judge(check::equals(24), 24), "agrees");
  EXPECT_EQ(judge(check::equals(24), 23), "disagrees");
  EXPECT_EQ(judge(check::is_true(), true), "agrees");
  EXPECT_EQ(judge(nullptr, 1.0), "not checkable");
}

TEST(Rules, CombinationsAndPointers) {
  const json m = {{"a", 1.0}, {"b", {{"x", 3.0}, {"y", 4.0}}}};
  EXPECT_EQ(judge(check::all({check::of("a", check::equals(1.0)),
                              check::of("b", check::each(check::above(2.0)))}),
                  m),
            "agrees");
  EXPECT_EQ(judge(check::of("b", check::each(check::above(3.5))), m), "disagrees");
  EXPECT_EQ(
      judge(check::any({check::of("a", check::above(5.0)), check::of("a", check::below(2.0))}), m),
      "agrees");
  EXPECT_EQ(judge(check::of("b/y", check::within(4.0, 0.0)), m), "agrees");
  EXPECT_EQ(describe(check::within(0.75, 0.03)), "agrees if |x - 0.75| <= 0.03");
  EXPECT_EQ(
      describe(check::all({check::of("a", check::above(0.5)), check::of("b", check::below(1.0))})),
      "agrees if a > 0.5 and b < 1");
}

TEST(Rules, NotANumberNeverAgrees) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const json& c : {check::within(1.0, 10.0), check::within_relative(1.0, 10.0),
                        check::at_least(-1e300), check::at_most(1e300)})
    EXPECT_EQ(judge(c, nan), "disagrees") << c.dump();
}

TEST(Rules, MalformedChecksAreRefused) {
  EXPECT_THROW(judge(json{{"test", "roughly"}}, 1.0), std::invalid_argument);
  EXPECT_THROW(judge(check::of("missing", check::above(0.0)), json{{"a", 1.0}}),
               std::invalid_argument);
  EXPECT_THROW(judge(check::above(0.0), "text"), std::invalid_argument);
  EXPECT_THROW(judge(check::each(check::above(0.0)), json::array()), std::invalid_argument);
  EXPECT_THROW(judge(json{{"test", "within"}, {"target", 1.0}}, 1.0), std::invalid_argument);
  EXPECT_THROW(judge(check::is_true(), 1.0), std::invalid_argument);
}

TEST(Rules, MarginInUnitsOfTheTolerance) {
  // Hand-worked: inside is positive, outside negative, the threshold 0.
  EXPECT_NEAR(margin(check::within(2.0, 0.1), 2.05).get<double>(), 0.5, 1e-12);
  EXPECT_NEAR(margin(check::within(2.0, 0.1), 2.3).get<double>(), -2.0, 1e-12);
  EXPECT_NEAR(margin(check::within_relative(1.0, 0.1), 1.05).get<double>(), 0.5, 1e-12);
  const json fit = {{"value", 0.66}, {"error", 0.01}};
  EXPECT_NEAR(margin(check::within_errors(0.65, 2, "value", "error"), fit).get<double>(), 0.5,
              1e-12);
  EXPECT_NEAR(margin(check::at_most(0.1), 0.089).get<double>(), 0.11, 1e-12);
  EXPECT_NEAR(margin(check::at_least(0.9), 0.45).get<double>(), -0.5, 1e-12);
  EXPECT_DOUBLE_EQ(margin(check::above(0.0), 0.25).get<double>(), 0.25);
  // all: the smallest; any: the largest; equalities have none.
  const json m = {{"a", 0.05}, {"b", 0.5}};
  EXPECT_NEAR(
      margin(check::all({check::of("a", check::at_most(0.1)), check::of("b", check::at_most(1.0))}),
             m)
          .get<double>(),
      0.5, 1e-12);
  EXPECT_NEAR(
      margin(check::any({check::of("a", check::at_most(0.1)), check::of("b", check::at_most(0.6))}),
             m)
          .get<double>(),
      0.5, 1e-12);
  EXPECT_TRUE(margin(check::equals(3), 3).is_null());
  // An "all" that fails on an equality has no distance to give (the bound alone would say +).
  EXPECT_TRUE(
      margin(check::all({check::of("a", check::equals(2.0)), check::of("b", check::at_most(1.0))}),
             m)
          .is_null());
  EXPECT_TRUE(margin(check::below(0.5), 0.5).is_null());  // on a strict bound: disagrees, 0
  EXPECT_TRUE(margin(nullptr, 1.0).is_null());
  // Its sign follows the verdict wherever both are defined.
  for (double x : {0.0, 0.04, 0.1, 0.16, 0.3})
    EXPECT_EQ(margin(check::within(0.1, 0.05), x).get<double>() >= 0,
              judge(check::within(0.1, 0.05), x) == "agrees")
        << x;
  EXPECT_THROW(margin(check::of("missing", check::above(0.0)), json{{"a", 1.0}}),
               std::invalid_argument);
  // A malformed rule behind a failing one in "all" (which judge's short circuit never reads)
  // is refused too, not read past.
  const json bad_second = check::all({check::of("a", check::above(5.0)), json{{"test", 3}}});
  EXPECT_EQ(judge(bad_second, json{{"a", 1.0}}), "disagrees");
  EXPECT_THROW(margin(bad_second, json{{"a", 1.0}}), std::invalid_argument);
  const json bad_error = check::within_errors(1.0, 2, "v", "missing");
  EXPECT_THROW(margin(check::any({check::at_least(0.0), bad_error}), json{{"v", 1.0}}),
               std::invalid_argument);
}

TEST(Rules, ScaledTolerancesForTheSensitivityTable) {
  EXPECT_EQ(scaled(check::within(2.0, 0.1), 0.5), check::within(2.0, 0.05));
  EXPECT_EQ(scaled(check::within_relative(2.0, 0.1), 2.0), check::within_relative(2.0, 0.2));
  EXPECT_EQ(scaled(check::within_errors(1.0, 2, "v", "e"), 2.0),
            check::within_errors(1.0, 4, "v", "e"));
  EXPECT_EQ(scaled(check::at_most(0.1), 2.0), check::at_most(0.2));
  EXPECT_EQ(scaled(check::below(1.0), 0.5), check::below(1.0));        // a qualitative threshold
  EXPECT_EQ(scaled(check::at_least(0.9), 2.0), check::at_least(0.9));  // lower bounds stay
  EXPECT_EQ(scaled(check::equals(4), 2.0), check::equals(4));
  EXPECT_EQ(scaled(check::of("x", check::at_most(0.1)), 0.5), check::of("x", check::at_most(0.05)));
  EXPECT_EQ(scaled(check::each(check::within(2.0, 0.2)), 0.5),
            check::each(check::within(2.0, 0.1)));
  // The fragile verdict the table is for: 0.089 against a bound of 0.1 flips at half of it.
  EXPECT_EQ(judge(check::at_most(0.1), 0.089), "agrees");
  EXPECT_EQ(judge(scaled(check::at_most(0.1), 0.5), 0.089), "disagrees");
}
