#include "support.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "restitution/stats.hpp"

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
  return -restitution::fit_power_law(x, y).beta;
}

Reference jacobi_reference(const restitution::Chain& c, double zeta) {
  const std::size_t n = c.size();
  std::vector<long double> a(n * n, 0.0L), v(n * n, 0.0L);
  for (std::size_t i = 0; i < n; ++i) {
    v[i * n + i] = 1.0L;
    const long double left = i > 0 ? c.springs[i - 1] : 0.0L,
                      right = i + 1 < n ? c.springs[i] : 0.0L;
    a[i * n + i] = (left + right + (i == 0 ? zeta : 0.0L)) / c.masses[i];
    if (i + 1 < n) {
      const long double off = -static_cast<long double>(c.springs[i]) /
                              std::sqrt(static_cast<long double>(c.masses[i]) * c.masses[i + 1]);
      a[i * n + i + 1] = a[(i + 1) * n + i] = off;
    }
  }
  for (int sweep = 0; sweep < 100; ++sweep) {
    long double off = 0;
    for (std::size_t p = 0; p < n; ++p)
      for (std::size_t q = p + 1; q < n; ++q) off += a[p * n + q] * a[p * n + q];
    if (off < 1e-40L) break;
    for (std::size_t p = 0; p < n; ++p) {
      for (std::size_t q = p + 1; q < n; ++q) {
        if (a[p * n + q] == 0) continue;
        const long double theta = (a[q * n + q] - a[p * n + p]) / (2 * a[p * n + q]);
        const long double t =
            (theta >= 0 ? 1 : -1) / (std::abs(theta) + std::sqrt(theta * theta + 1));
        const long double cs = 1 / std::sqrt(t * t + 1), sn = t * cs;
        for (std::size_t k = 0; k < n; ++k) {  // columns p, q
          const long double akp = a[k * n + p], akq = a[k * n + q];
          a[k * n + p] = cs * akp - sn * akq;
          a[k * n + q] = sn * akp + cs * akq;
        }
        for (std::size_t k = 0; k < n; ++k) {  // rows p, q
          const long double apk = a[p * n + k], aqk = a[q * n + k];
          a[p * n + k] = cs * apk - sn * aqk;
          a[q * n + k] = sn * apk + cs * aqk;
        }
        for (std::size_t k = 0; k < n; ++k) {
          const long double vkp = v[k * n + p], vkq = v[k * n + q];
          v[k * n + p] = cs * vkp - sn * vkq;
          v[k * n + q] = sn * vkp + cs * vkq;
        }
      }
    }
  }
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](auto x, auto y) { return a[x * n + x] < a[y * n + y]; });
  Reference r;
  for (std::size_t j : order) {
    r.lambda.push_back(std::max(0.0L, a[j * n + j]));
    r.g.push_back(std::abs(v[0 * n + j]));
  }
  return r;
}

}  // namespace restitution::testing
