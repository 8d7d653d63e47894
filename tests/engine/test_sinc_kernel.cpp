// The windowed sinc of the convolution engine (sinc_kernel.hpp): interpolating, accurate on
// tones of the band, its derivatives those of the interpolant.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "engine/sinc_kernel.hpp"

namespace restitution::engine {
namespace {

TEST(SincKernel, InterpolatesAtTheGridPoints) {
  const SincKernel psi(0.7, 20, 2.0);
  std::vector<double> w(psi.count());
  psi.weights(0.0, w.data(), nullptr, nullptr);
  for (int p = -19; p <= 20; ++p) {
    EXPECT_NEAR(w[static_cast<std::size_t>(p + 19)], p == 0 ? 1.0 : 0.0, 1e-15) << p;
  }
}

TEST(SincKernel, ToneErrorsFallWithTheWindowAsMeasured) {
  // docs/numerics.md's table: sigma = 2, W = 12 / 16 / 20 / 24.
  const double w12 = SincKernel(1.0, 12, 2.0).tone_errors().delta[0];
  const double w16 = SincKernel(1.0, 16, 2.0).tone_errors().delta[0];
  const SincKernel::ToneErrors w20 = SincKernel(1.0, 20, 2.0).tone_errors();
  EXPECT_LT(w12, 1e-8);
  EXPECT_GT(w12, 1e-10);
  EXPECT_LT(w16, 2e-11);
  EXPECT_LT(w20.delta[0], 3e-14);
  EXPECT_LT(w20.delta[1], 6e-14);
  EXPECT_LT(w20.delta[2], 1e-12);
  // The sampled sup is converged: a grid twice as fine in omega and u changes it by < 10 %.
  const SincKernel::ToneErrors fine = SincKernel(1.0, 20, 2.0).tone_errors(193, 65);
  EXPECT_LT(fine.delta[0], 1.1 * w20.delta[0]);
}

TEST(SincKernel, DerivativeWeightsDifferentiateABandLimitedSignal) {
  // f(t) = sum of tones in the band; f' and f'' from the grid samples by psi' and psi''.
  const double h = 0.5;
  const SincKernel psi(h, 20, 2.0);
  const double wmax = psi.omega_max();
  const double omega[3] = {0.1 * wmax, 0.55 * wmax, 0.97 * wmax}, amp[3] = {1.0, -0.4, 0.25};
  const auto f = [&](double t, int r) {
    double s = 0;
    for (int i = 0; i < 3; ++i) {
      const double w = omega[i];
      s += amp[i] * (r == 0   ? std::sin(w * t)
                     : r == 1 ? w * std::cos(w * t)
                              : -w * w * std::sin(w * t));
    }
    return s;
  };
  std::vector<double> w0(psi.count()), w1(psi.count()), w2(psi.count());
  for (const double u : {0.0, 0.13, 0.5, 0.87}) {
    const long long i = 40;
    psi.weights(u, w0.data(), w1.data(), w2.data());
    double v[3] = {0, 0, 0};
    for (int p = -19; p <= 20; ++p) {
      const double fm = f(static_cast<double>(i + p) * h, 0);
      const std::size_t at = static_cast<std::size_t>(p + 19);
      v[0] += fm * w0[at];
      v[1] += fm * w1[at];
      v[2] += fm * w2[at];
    }
    const double t = (static_cast<double>(i) + u) * h;
    EXPECT_NEAR(v[0], f(t, 0), 1e-13);
    EXPECT_NEAR(v[1], f(t, 1), 1e-13 * wmax);
    EXPECT_NEAR(v[2], f(t, 2), 2e-12 * wmax * wmax);
  }
}

}  // namespace
}  // namespace restitution::engine
