// The double-precision passes over the modes (mode_sums.hpp), vectorised.
//
// glibc's libmvec provides SIMD sin/cos (<= 4 ulp); declaring them `omp declare simd` lets gcc
// call the vector versions from these loops without -ffast-math (which would also relax the
// rest of the arithmetic). This file is compiled with -fopenmp-simd -fno-builtin-sin/cos.
// Within a block the lanes accumulate in a fixed order chosen at compile time, and blocks are
// combined pairwise, so a given binary gives bit-identical sums on every run.
#include <algorithm>
#include <cmath>
#include <vector>

#include "restitution/mode_sums.hpp"

extern "C" {
#pragma omp declare simd notinbranch
double sin(double) noexcept;
#pragma omp declare simd notinbranch
double cos(double) noexcept;
}

namespace restitution {

template <>
ModeSums<double> mode_sums(const ModeArrays<double>& modes, const Amplitudes<double>& c, double tau,
                           std::size_t first, std::size_t last) {
  const double* __restrict w = modes.omega.data();
  const double* __restrict h = modes.h.data();
  const double* __restrict hw = modes.h_omega.data();
  const double* __restrict cr = c.re.data();
  const double* __restrict ci = c.im.data();
  std::vector<std::array<double, 4>> parts(mode_blocks(first, last));
  for (std::size_t b = 0; b < parts.size(); ++b) {
    const std::size_t begin = first + b * mode_block, end = std::min(last, begin + mode_block);
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
#pragma omp simd reduction(+ : s0, s1, s2, s3)
    for (std::size_t j = begin; j < end; ++j) {
      const double sn = sin(w[j] * tau), cs = cos(w[j] * tau);
      const double re = cr[j] * cs + ci[j] * sn, im = ci[j] * cs - cr[j] * sn;
      const double how = h[j] * w[j];
      s0 += hw[j] * re;
      s1 += h[j] * im;
      s2 -= how * re;
      s3 -= how * w[j] * im;
    }
    parts[b] = {s0, s1, s2, s3};
  }
  ModeSums<double> out;
  out.derivative = pairwise_sum(parts.data(), parts.size());
  return out;
}

template <>
KickSums<double> rotate_and_kick(const ModeArrays<double>& modes, Amplitudes<double>& c,
                                 const Phases<double>& phases, double delta, double speed,
                                 std::size_t first, std::size_t last) {
  const double* __restrict w = modes.omega.data();
  const double* __restrict h = modes.h.data();
  const double* __restrict hw = modes.h_omega.data();
  const double* __restrict kick = modes.kick.data();
  const double* __restrict pc = phases.cos.data();
  const double* __restrict ps = phases.sin.data();
  double* __restrict cr = c.re.data();
  double* __restrict ci = c.im.data();
  std::vector<std::array<double, 9>> parts(mode_blocks(first, last));
  for (std::size_t b = 0; b < parts.size(); ++b) {
    const std::size_t begin = first + b * mode_block, end = std::min(last, begin + mode_block);
    double s0 = 0, s1 = 0, s2 = 0, s3 = 0, b0 = 0, b1 = 0, b2 = 0, b3 = 0, e = 0;
#pragma omp simd reduction(+ : s0, s1, s2, s3, b0, b1, b2, b3, e)
    for (std::size_t j = begin; j < end; ++j) {
      double dc, ds;
      small_angle(w[j] * delta, dc, ds);
      const double cs = pc[j] * dc - ps[j] * ds;
      const double sn = ps[j] * dc + pc[j] * ds;
      const double re = cr[j] * cs + ci[j] * sn;
      const double im = ci[j] * cs - cr[j] * sn + speed * kick[j];
      cr[j] = re;
      ci[j] = im;
      const double how = h[j] * w[j];
      const double mag2 = re * re + im * im;
      const double mag = std::sqrt(mag2);
      s0 += hw[j] * re;
      s1 += h[j] * im;
      s2 -= how * re;
      s3 -= how * w[j] * im;
      b0 += hw[j] * mag;
      b1 += h[j] * mag;
      b2 += how * mag;
      b3 += how * w[j] * mag;
      e += mag2 / 2;
    }
    parts[b] = {s0, s1, s2, s3, b0, b1, b2, b3, e};
  }
  const std::array<double, 9> total = pairwise_sum(parts.data(), parts.size());
  KickSums<double> out;
  for (int k = 0; k < 4; ++k) {
    out.derivative[k] = total[k];
    out.bound[k] = total[4 + k];
  }
  out.energy = total[8];
  return out;
}

}  // namespace restitution
