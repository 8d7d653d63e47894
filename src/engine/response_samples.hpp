#pragma once
// Samples of particle 1's internal impulse response on the convolution engine's grid,
//   b_d = G(d h) = sum_{j>=1} (g_j^2 / (m_1 omega_j)) sin(omega_j d h),
// for a range of lags at once: a type-1 non-uniform FFT (nufft.hpp) of the modes, or the direct
// sum where that is cheaper. Error below 1e-13 C_0, C_0 = sum_j g_j^2 / (m_1 omega_j)
// (tests/engine/test_response_samples.cpp: against direct sums and, for the homogeneous chain,
// against the closed form G'(t) = J_1(2t) / t before the far end's echo).
#include <cstddef>
#include <span>
#include <vector>

#include "restitution/chain.hpp"
#include "restitution/spectrum.hpp"

namespace restitution::engine {

// The modes as the samples need them; the weights come from the spectrum as they are used (at
// 10^8 particles two more arrays would be 1.6 GB). The spectrum must outlive this.
struct ResponseModes {
  ResponseModes(const Chain& chain, const Spectrum& spectrum, double h);
  std::vector<double> xi;  // omega_j h / (2 pi), j >= 1 (in [0, 1/4] on the engine's grid)
  double g2(std::size_t i) const noexcept {  // g_j^2 / m_1, j = i + 1
    return spectrum_->g[i + 1] * spectrum_->g[i + 1] / m1_;
  }
  double c(std::size_t i) const noexcept { return g2(i) / spectrum_->omega[i + 1]; }

 private:
  const Spectrum* spectrum_;
  double m1_;
};

// out[i] = b_{first + i}.
void response_samples(const ResponseModes& modes, std::size_t first, std::span<double> out);
// The same by direct sums, O(n) per sample (reference and small ranges).
void response_samples_direct(const ResponseModes& modes, std::size_t first, std::span<double> out);
// Both at once (one transform's spreading for the two): value = G, slope = G'.
void response_pair_samples(const ResponseModes& modes, std::size_t first, std::span<double> value,
                           std::span<double> slope);
// The velocity response G'(d h) = sum_j (g_j^2 / m_1) cos(omega_j d h) by the same transform.
void response_derivative_samples(const ResponseModes& modes, std::size_t first,
                                 std::span<double> out);

}  // namespace restitution::engine
