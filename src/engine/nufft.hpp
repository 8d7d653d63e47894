#pragma once
// Non-uniform FFTs on FFTW (fft.hpp): sums of exponentials at non-uniform frequencies, for the
// convolution engine's kernel samples (type 1) and its final mode amplitudes (type 2).
//
// Both spread to (or interpolate from) a grid oversampled twice with the Kaiser-Bessel kernel
// phi(x) = I0(beta sqrt(1 - (x/w)^2)), |x| <= w grid points, and divide by its Fourier transform
// phi^(nu) = 2 w sinh(sqrt(beta^2 - (2 pi w nu)^2)) / sqrt(beta^2 - (2 pi w nu)^2), known in
// closed form. The aliases of the oversampled grid sit where phi^ is ~e^(-beta) below its value
// in the band: with beta = pi w sqrt(2.25 - 0.8 / w^2) (Beatty et al. for sigma = 2) and w = 10
// the sums come out within ~5e-14 of sum |c_j| (at the band's edge the division by phi^, ~15x
// below its peak, scales the transform's rounding; tests/engine/test_nufft.cpp, against direct
// sums). O(n w + L log L), L = 2 x (outputs or inputs); type 2's grid is real (8 L bytes).
#include <complex>
#include <cstddef>
#include <functional>
#include <span>
#include <vector>

#include "engine/fft.hpp"

namespace restitution::engine {

// exp(2 pi i xi k) for an integer k of any size, as accurate as xi (the turns' fraction exactly).
std::complex<double> unit_phase(double xi, long long k);

// out[d] = sum_j c_j exp(2 pi i xi_j (d - D/2)), d = 0 .. D-1, for xi_j in [-1/2, 1/2); D even.
void nufft_type1(std::span<const double> xi, std::span<const std::complex<double>> c,
                 std::span<std::complex<double>> out);
// The same for several strength sets c[s] -> out[s] at once (one spreading's weights for all).
void nufft_type1(std::span<const double> xi,
                 std::span<const std::span<const std::complex<double>>> c,
                 std::span<const std::span<std::complex<double>>> out);

// The same in steps, for strengths made a block of modes at a time (no O(n) strength arrays):
// spread() any number of times, then finish() once.
class Type1Sums {
 public:
  Type1Sums(std::size_t outputs, std::size_t sets);  // outputs even
  ~Type1Sums();
  void spread(std::span<const double> xi, std::span<const std::span<const std::complex<double>>> c);
  void finish(std::span<const std::span<std::complex<double>>> out);

 private:
  std::size_t outputs_, size_ = 0;
  std::vector<FftwBuffer<std::complex<double>>> grids_;
};

// out[j] = sum_k a_k exp(2 pi i xi_j k), k = 0 .. K-1, for xi_j in [-1/2, 1/2).
void nufft_type2(std::span<const double> a, std::span<const double> xi,
                 std::span<std::complex<double>> out);
// The same with a_k = a(k), k < K, asked once each in order (inputs held in pieces).
void nufft_type2(std::size_t K, const std::function<double(std::size_t)>& a,
                 std::span<const double> xi, std::span<std::complex<double>> out);

}  // namespace restitution::engine
