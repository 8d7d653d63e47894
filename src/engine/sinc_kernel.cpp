#include "engine/sinc_kernel.hpp"

#include <algorithm>
#include <complex>
#include <stdexcept>

#include "engine/bessel_series.hpp"

namespace restitution::engine {

SincKernel::SincKernel(double h, int half_width, double sigma)
    : h_(h),
      sigma_(sigma),
      beta_(std::numbers::pi * half_width * (1.0 - 1.0 / sigma)),
      w_(half_width) {
  if (!(h > 0) || half_width < 2 || half_width > 64 || !(sigma > 1))
    throw std::invalid_argument("SincKernel");
  series_ = bessel_i0_series(beta_);
  double sum = 0;  // I0(beta), the same order of terms as the series' own sum
  for (const double c : series_) sum += c;
  for (double& c : series_) c /= sum;
}

void SincKernel::weights(double u, double* w0, double* w1, double* w2) const noexcept {
  constexpr int max_points = 128;
  const int count = 2 * w_;
  double z[max_points], q[max_points], q1[max_points], q2[max_points];
  const double wh = static_cast<double>(w_) * h_;
  for (int i = 0; i < count; ++i) {
    const double uu = (u - (i - w_ + 1)) / w_;
    z[i] = std::max(0.0, 1.0 - uu * uu);
    q[i] = 0;
    q1[i] = 0;
    q2[i] = 0;
  }
  // Horner for Q, Q' and Q'' at once, across the points (vectorised).
  if (w2) {
    for (std::size_t k = series_.size(); k-- > 0;) {
      const double c = series_[k];
#pragma omp simd
      for (int i = 0; i < count; ++i) {
        q2[i] = q2[i] * z[i] + 2 * q1[i];
        q1[i] = q1[i] * z[i] + q[i];
        q[i] = q[i] * z[i] + c;
      }
    }
  } else {
    for (std::size_t k = series_.size(); k-- > 0;) {
      const double c = series_[k];
#pragma omp simd
      for (int i = 0; i < count; ++i) {
        q1[i] = q1[i] * z[i] + q[i];
        q[i] = q[i] * z[i] + c;
      }
    }
  }
  const double pi = std::numbers::pi;
  const double sin_u = std::sin(pi * u), cos_u = std::cos(pi * u);
  const double ds = pi / h_;  // dx/ds
  for (int i = 0; i < count; ++i) {
    const int p = i - w_ + 1;
    const double x = pi * (u - p), s = (u - p) * h_;
    const double sign = (p % 2 == 0) ? 1.0 : -1.0;
    const double sx = sign * sin_u, cx = sign * cos_u;
    double S, S1, S2;  // sinc and its x-derivatives
    if (std::abs(x) < 1.0) {
      // Series (error below 1 / 21!): the closed forms cancel near x = 0.
      const double x2 = x * x;
      S = 0;
      S1 = 0;
      S2 = 0;
      double fact = 1;                  // (2k+1)!
      double xp = 1, xp1 = 0, xp2 = 0;  // x^(2k), x^(2k-1), x^(2k-2)
      for (int k = 0; k < 10; ++k) {
        if (k > 0) {
          fact *= static_cast<double>((2 * k) * (2 * k + 1));
          xp2 = (k == 1) ? 1.0 : xp2 * x2;
          xp1 = (k == 1) ? x : xp1 * x2;
          xp = xp * x2;
        }
        const double c = ((k % 2 == 0) ? 1.0 : -1.0) / fact;
        S += c * xp;
        S1 += c * (2 * k) * xp1;
        S2 += c * (2 * k) * (2 * k - 1) * xp2;
      }
    } else {
      S = sx / x;
      S1 = (x * cx - sx) / (x * x);
      S2 = (-x * x * sx - 2 * x * cx + 2 * sx) / (x * x * x);
    }
    const double dz = -2 * s / (wh * wh), d2z = -2 / (wh * wh);
    const double K = q[i], K1 = q1[i] * dz, K2 = q2[i] * dz * dz + q1[i] * d2z;
    w0[i] = S * K;
    if (w1) w1[i] = ds * S1 * K + S * K1;
    if (w2) w2[i] = ds * ds * S2 * K + 2 * ds * S1 * K1 + S * K2;
  }
}

SincKernel::ToneErrors SincKernel::tone_errors(int omega_samples, int u_samples) const {
  ToneErrors out{{0, 0, 0}};
  const std::size_t c = count();
  std::vector<double> w0(c), w1(c), w2(c);
  const double wmax = omega_max();
  for (int iu = 0; iu < u_samples; ++iu) {
    const double u = static_cast<double>(iu) / u_samples;
    weights(u, w0.data(), w1.data(), w2.data());
    for (int io = 0; io < omega_samples; ++io) {
      const double omega = wmax * io / (omega_samples - 1);
      std::complex<double> sum[3] = {0, 0, 0};
      for (int p = -w_ + 1; p <= w_; ++p) {
        const std::complex<double> e = std::polar(1.0, omega * p * h_);
        const std::size_t at = static_cast<std::size_t>(p + w_ - 1);
        sum[0] += w0[at] * e;
        sum[1] += w1[at] * e;
        sum[2] += w2[at] * e;
      }
      const std::complex<double> exact = std::polar(1.0, omega * u * h_);
      const std::complex<double> io_omega(0, omega);
      const double scale[3] = {1, wmax, wmax * wmax};
      const std::complex<double> want[3] = {exact, io_omega * exact, io_omega * io_omega * exact};
      for (int r = 0; r < 3; ++r) {
        out.delta[r] = std::max(out.delta[r], std::abs(sum[r] - want[r]) / scale[r]);
      }
    }
  }
  return out;
}

}  // namespace restitution::engine
