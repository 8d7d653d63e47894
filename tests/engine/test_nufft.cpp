// Non-uniform FFTs (nufft.hpp) against direct sums, and the response samples
// (response_samples.hpp) against direct sums and the homogeneous chain's closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <random>
#include <vector>

#include "engine/convolution_engine.hpp"
#include "engine/nufft.hpp"
#include "engine/response_samples.hpp"
#include "restitution/chain.hpp"
#include "restitution/spectrum.hpp"

namespace restitution::engine {
namespace {

TEST(Nufft, TypeOneMatchesDirectSums) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(-0.5, 0.5);
  for (const std::size_t count : {1u, 7u, 300u}) {
    for (const std::size_t D : {2u, 64u, 1000u}) {
      std::vector<double> xi(count);
      std::vector<std::complex<double>> c(count);
      double norm = 0;
      for (std::size_t j = 0; j < count; ++j) {
        xi[j] = unit(rng);
        c[j] = {unit(rng), unit(rng)};
        norm += std::abs(c[j]);
      }
      std::vector<std::complex<double>> out(D);
      nufft_type1(xi, c, out);
      double worst = 0;
      for (std::size_t d = 0; d < D; ++d) {
        std::complex<double> s = 0;
        const long long k = static_cast<long long>(d) - static_cast<long long>(D / 2);
        for (std::size_t j = 0; j < count; ++j) s += c[j] * unit_phase(xi[j], k);
        worst = std::max(worst, std::abs(out[d] - s));
      }
      EXPECT_LT(worst, 1e-13 * norm) << count << " " << D;
    }
  }
}

TEST(Nufft, TypeTwoMatchesDirectSums) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> unit(-0.5, 0.5);
  for (const std::size_t K : {1u, 33u, 2000u}) {
    std::vector<double> a(K), xi(200);
    double norm = 0;
    for (double& x : a) norm += std::abs(x = unit(rng));
    for (double& x : xi) x = unit(rng);
    std::vector<std::complex<double>> out(xi.size());
    nufft_type2(a, xi, out);
    double worst = 0;
    for (std::size_t j = 0; j < xi.size(); ++j) {
      std::complex<double> s = 0;
      for (std::size_t k = 0; k < K; ++k) s += a[k] * unit_phase(xi[j], static_cast<long long>(k));
      worst = std::max(worst, std::abs(out[j] - s));
    }
    EXPECT_LT(worst, 1e-14 * norm) << K;
  }
}

TEST(Nufft, UnitPhaseKeepsThePrecisionOfXiAtLargeIndices) {
  const double xi = 0.123456789012345;
  const long long k = 1LL << 40;
  // exp(2 pi i xi k) with xi k's fraction from long double arithmetic (exact here: 64 bits).
  const long double turns = static_cast<long double>(xi) * static_cast<long double>(k);
  const long double frac = turns - std::floor(turns);
  const std::complex<double> want =
      std::polar(1.0, static_cast<double>(2 * std::numbers::pi_v<long double> * frac));
  EXPECT_LT(std::abs(unit_phase(xi, k) - want), 1e-15);
}

TEST(ResponseSamples, TransformMatchesDirectSums) {
  for (const Chain& chain :
       {homogeneous(300), cushioned(301, 0.2), random_chain(500, 4, 0.5, 0.3)}) {
    const Spectrum s = spectrum(chain);
    const ConvolutionGrid grid = convolution_grid(s);
    const ResponseModes modes(chain, s, grid.h);
    double C0 = 0;
    for (std::size_t i = 0; i < modes.xi.size(); ++i) C0 += modes.c(i);
    for (const std::size_t first : {0u, 4096u}) {
      std::vector<double> fast(4096), direct(4096);
      response_samples(modes, first, fast);
      response_samples_direct(modes, first, direct);
      double worst = 0;
      for (std::size_t i = 0; i < fast.size(); ++i)
        worst = std::max(worst, std::abs(fast[i] - direct[i]));
      EXPECT_LT(worst, 1e-14 * C0) << chain.name << " from lag " << first;
    }
  }
}

TEST(ResponseSamples, LongRangesComeInPiecesThatJoinSeamlessly) {
  // Past 2^23 lags the pair transform works piece by piece (bounded work space): samples on both
  // sides of the seam, and at the far end, against direct sums.
  const Chain chain = random_chain(120, 5, 0.4, 0.2);
  const Spectrum s = spectrum(chain);
  const ConvolutionGrid grid = convolution_grid(s);
  const ResponseModes modes(chain, s, grid.h);
  double C0 = 0, C1 = 0;
  for (std::size_t i = 0; i < modes.xi.size(); ++i) {
    C0 += modes.c(i);
    C1 += modes.g2(i);
  }
  const std::size_t first = 12345, size = (std::size_t{1} << 23) + 1001;
  std::vector<double> value(size), slope(size);
  response_pair_samples(modes, first, value, slope);
  double worst0 = 0, worst1 = 0;
  for (const std::size_t at : {std::size_t{0}, (std::size_t{1} << 23) - 40, size - 40}) {
    std::vector<double> v(80), d(80);
    const std::size_t count = std::min<std::size_t>(80, size - at);
    v.resize(count);
    d.resize(count);
    response_samples_direct(modes, first + at, v);
    response_derivative_samples(modes, first + at, d);  // direct: 120 modes x 80 lags
    for (std::size_t i = 0; i < count; ++i) {
      worst0 = std::max(worst0, std::abs(value[at + i] - v[i]));
      worst1 = std::max(worst1, std::abs(slope[at + i] - d[i]));
    }
  }
  EXPECT_LT(worst0, 1e-13 * C0);
  EXPECT_LT(worst1, 1e-13 * C1);
}

TEST(ResponseSamples, HomogeneousChainFollowsTheBesselClosedForm) {
  // Before the far end's echo (t < 2n) particle 1 of a homogeneous chain (m = k = 1) answers an
  // impulse like that of a semi-infinite chain: G'(t) + 1/M = J_1(2t) / t.
  const std::size_t n = 2000;
  const Chain chain = homogeneous(n);
  const Spectrum s = closed_form_spectrum(chain);
  const ConvolutionGrid grid = convolution_grid(s);
  const ResponseModes modes(chain, s, grid.h);
  std::vector<double> slope(8192);
  response_derivative_samples(modes, 0, slope);
  double worst = 0;
  for (std::size_t d = 1; d < slope.size(); ++d) {
    const double t = static_cast<double>(d) * grid.h;
    if (t > 1.5 * static_cast<double>(n)) break;
    const double bessel = std::cyl_bessel_j(1.0, 2 * t) / t;
    worst = std::max(worst, std::abs(slope[d] + 1.0 / static_cast<double>(n) - bessel));
  }
  EXPECT_LT(worst, 1e-13);
  EXPECT_NEAR(slope[0] + 1.0 / static_cast<double>(n), 1.0, 1e-14);  // G'(0) = 1 / m_1
}

}  // namespace
}  // namespace restitution::engine
