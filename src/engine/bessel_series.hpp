#pragma once
// I0(beta sqrt z) = sum_k c_k z^k, c_k = (beta^2 / 4)^k / (k!)^2: the Kaiser-Bessel windows'
// power series in z = 1 - u^2 (all terms positive, so no cancellation for z in [0, 1]), to the
// term that no longer changes the sum at z = 1 in double (sinc_kernel.cpp, nufft.cpp).
#include <vector>

namespace restitution::engine {

inline std::vector<double> bessel_i0_series(double beta) {
  std::vector<double> series;
  const double q = beta * beta / 4;
  double term = 1, sum = 0;
  for (int k = 0; k < 400; ++k) {
    if (k > 0) term *= q / (static_cast<double>(k) * static_cast<double>(k));
    series.push_back(term);
    sum += term;
    if (k * k > q && term < 1e-19 * sum) break;
  }
  return series;
}

}  // namespace restitution::engine
