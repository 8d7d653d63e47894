#include "support.hpp"

#include <cmath>
#include <cstdio>
#include <vector>

namespace restitution::testing {
namespace {
std::string g17(double x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}
}  // namespace

::testing::AssertionResult near_relative(double actual, double expected, double tol) {
  const double err = std::abs(actual - expected);
  if (err <= tol * std::abs(expected)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "observed " << g17(actual) << ", expected " << g17(expected) << ": relative difference "
         << err / std::abs(expected) << " exceeds " << tol;
}

::testing::AssertionResult near_absolute(double actual, double expected, double tol) {
  const double err = std::abs(actual - expected);
  if (err <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "observed " << g17(actual) << ", expected " << g17(expected) << ": difference " << err
         << " exceeds " << tol;
}

double fitted_power(const std::vector<double>& x, const std::vector<double>& y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double lx = std::log(x[i]), ly = std::log(y[i]);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace restitution::testing
