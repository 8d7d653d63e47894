#pragma once
// Test helpers that print both numbers on failure. They are tested themselves (test_support.cpp):
// a helper that cannot fail would make every test using it meaningless.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "restitution/chain.hpp"

namespace restitution::testing {

// |actual - expected| <= tol * |expected| (tol relative); NaN never passes.
::testing::AssertionResult near_relative(double actual, double expected, double tol);
// |actual - expected| <= tol; NaN never passes.
::testing::AssertionResult near_absolute(double actual, double expected, double tol);

// Least-squares slope of log(y) against log(x): the fitted order of a power law y ~ x^slope.
double fitted_power(const std::vector<double>& x, const std::vector<double>& y);

// Independent reference spectrum: cyclic Jacobi on the dense D = M^-1/2 K M^-1/2 (plus a wall
// spring zeta on particle 1 when zeta > 0) in long double. Ascending eigenvalues and |first
// components| of the eigenvectors.
struct Reference {
  std::vector<long double> lambda, g;
};
Reference jacobi_reference(const Chain& chain, double zeta = 0.0);

}  // namespace restitution::testing
