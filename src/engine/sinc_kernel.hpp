#pragma once
// The windowed sinc that moves band-limited functions on and off a uniform grid (the convolution
// engine, docs/numerics.md "A sub-quadratic hard wall").
//
//   psi(s) = sinc(pi s / h) * KB(s / (W h)),   KB(u) = I0(beta sqrt(1 - u^2)) / I0(beta), |u| <= 1
//
// For f band-limited to |omega| <= omega_max = pi / (sigma h):
//   f(t) ~ sum_k f(k h) psi(t - k h)       (interpolation; psi(k h) = delta_k0)
//   J f(t - s) ~ sum_k J psi(s - k h) f(t - k h)   for every t (spreading an impulse at s)
// with beta = pi W (1 - 1 / sigma): the window's main lobe then fills the guard band between
// omega_max and the grid's Nyquist pi / h. The cutoff must be pi / h exactly (another costs 4-5
// digits). I0 is its power series in z = 1 - u^2 (all terms positive: no cancellation), so psi,
// psi' and psi'' are smooth to the window's edge.
#include <cmath>
#include <cstddef>
#include <numbers>
#include <vector>

namespace restitution::engine {

class SincKernel {
 public:
  SincKernel(double h, int half_width, double sigma);
  double h() const noexcept { return h_; }
  int half_width() const noexcept { return w_; }
  double sigma() const noexcept { return sigma_; }
  double omega_max() const noexcept { return std::numbers::pi / (sigma_ * h_); }

  // The 2W weights of the grid points m = i + p, p = -W+1 .. W, for the point t = (i + u) h,
  // 0 <= u < 1: w0[p + W - 1] = psi((u - p) h), w1 = psi', w2 = psi'' (w1, w2 may be null).
  void weights(double u, double* w0, double* w1, double* w2) const noexcept;
  std::size_t count() const noexcept { return static_cast<std::size_t>(2 * w_); }

  // The kernel's measured worst error on unit tones of |omega| <= omega_max, sampled densely in
  // omega and in u: delta[r] = max |sum_k psi^(r)(s - kh) e^{i omega k h} - (i omega)^r
  // e^{i omega s}| / omega_max^r, r = 0, 1, 2. (A sampled sup, not a proof; the grid is fine
  // enough that a finer one changes it by under 10 %, tests/engine/test_sinc_kernel.cpp.)
  struct ToneErrors {
    double delta[3];
  };
  ToneErrors tone_errors(int omega_samples = 97, int u_samples = 33) const;

 private:
  double h_, sigma_, beta_;
  int w_;
  std::vector<double> series_;  // I0(beta sqrt z) = sum_k series_[k] z^k, divided by I0(beta)
};

}  // namespace restitution::engine
