#pragma once
// Test helpers that print both numbers on failure. They are tested themselves (test_support.cpp):
// a helper that cannot fail would make every test using it meaningless.
#include <gtest/gtest.h>

#include <string>

namespace restitution::testing {

// |actual - expected| <= tol * |expected| (tol relative); NaN never passes.
::testing::AssertionResult near_relative(double actual, double expected, double tol);
// |actual - expected| <= tol; NaN never passes.
::testing::AssertionResult near_absolute(double actual, double expected, double tol);

// Least-squares slope of log(y) against log(x): the fitted order of a power law y ~ x^slope.
double fitted_power(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace restitution::testing
