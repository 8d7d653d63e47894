#pragma once
// The sums over internal modes (j >= 2) that carry the hard-wall mapping, paper Eqs. 9-13.
// With h_j = g_j / sqrt(m_1), C_j = omega_j alpha_j + i alpha_j' (mass weighted, E_j = |C_j|^2 / 2)
// and R_j(tau) = Re[C_j e^{-i omega_j tau}], I_j(tau) = Im[C_j e^{-i omega_j tau}]:
//
//   y_1   (internal part) =  sum_j (h_j / omega_j) R_j      (Eq. 13)
//   y_1'                  =  sum_j h_j I_j                  (Eq. 12)
//   y_1''                 = -sum_j h_j omega_j R_j
//   y_1'''                = -sum_j h_j omega_j^2 I_j
//
// The wall's impulse at speed v (Eq. 11): C_j <- C_j e^{-i omega_j tau} + i v b_j, b_j = 2
// sqrt(m_1) g_j.
//
// Three passes:
//   mode_sums           search steps; for double, vectorised libmvec sin/cos (<= 4 ulp)
//   mode_sums_accurate  the jet at an impact; scalar sin/cos (<= 1 ulp), phases kept
//   rotate_and_kick     the impulse; rotates by the kept phases times e^{-i omega_j delta} for
//                       the small remaining delta, summed as a Taylor series: no transcendental.
// Only accurate phases enter the dynamics, so the 4-ulp search never degrades eta: measured at
// n = 1000, eta from libmvec rotations was off by 1.4e-11, from accurate ones by 4e-13.
//
// Summation order is fixed: blocks of `mode_block` modes, each summed in order (SIMD lanes for
// double), block sums combined pairwise. So results are bit-identical from run to run, and the
// rounding error of each sum is at most ~(mode_block + log2(blocks) + sin/cos ulps) eps *
// sum|terms|, inside the band that first_return.hpp allows for.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

namespace restitution {

inline constexpr std::size_t mode_block = 256;

template <class Real>
struct ModeArrays {           // constants of the internal modes j >= 2 (index 0 is mode 2)
  std::vector<Real> omega;    // omega_j
  std::vector<Real> h;        // g_j / sqrt(m_1)
  std::vector<Real> h_omega;  // h_j / omega_j
  std::vector<Real> kick;     // 2 sqrt(m_1) g_j
  Real omega_max = 0;

  std::size_t size() const noexcept { return omega.size(); }
};

template <class Real>
struct Amplitudes {  // C_j = re + i im, internal modes, at the current reference time
  std::vector<Real> re, im;
};

template <class Real>
struct Phases {  // cos, sin of omega_j tau at one tau, from mode_sums_accurate
  std::vector<Real> cos, sin;
  Real tau = 0;
};

template <class Real>
struct ModeSums {
  std::array<Real, 4> derivative{};  // internal parts of y_1, y_1', y_1'', y_1''' at tau
};

template <class Real>
struct KickSums {
  std::array<Real, 4> derivative{};  // as ModeSums, of the new amplitudes at tau = 0
  std::array<Real, 4> bound{};       // B_k = sum_j h_j |C_j| omega_j^(k-1): |d^k y / dtau^k| <= B_k
  Real energy = 0;                   // sum_j |C_j|^2 / 2
};

// Largest |omega_j delta| for which rotate_and_kick's series is used (truncation < 3e-21).
inline constexpr double kick_series_limit = 0.01;

// Pairwise sum of per-block partial results, in a fixed order.
template <class T>
T pairwise_sum(const T* parts, std::size_t count) {
  if (count == 0) return T{};
  if (count == 1) return parts[0];
  const std::size_t half = count / 2;
  T left = pairwise_sum(parts, half);
  const T right = pairwise_sum(parts + half, count - half);
  for (std::size_t k = 0; k < left.size(); ++k) left[k] += right[k];
  return left;
}

inline std::size_t mode_blocks(std::size_t begin, std::size_t end) {
  return (end - begin + mode_block - 1) / mode_block;
}

// e^{-i x} for |x| <= kick_series_limit: cos x = 1 - x^2/2 + x^4/24 - x^6/720, sin x = x -
// x^3/6 + x^5/120 - x^7/5040; truncation below x^8/8! = 2.5e-21.
template <class Real>
inline void small_angle(Real x, Real& cs, Real& sn) {
  const Real x2 = x * x;
  cs = 1 - x2 / 2 * (1 - x2 / 12 * (1 - x2 / 30));
  sn = x * (1 - x2 / 6 * (1 - x2 / 20 * (1 - x2 / 42)));
}

// The jet sums at tau over the modes [begin, end). With keep_phases the phases are stored for
// rotate_and_kick (the accurate pass); without, the loop vectorises (the fast pass).
template <bool keep_phases, class Real>
ModeSums<Real> jet_sums(const ModeArrays<Real>& modes, const Amplitudes<Real>& c, Real tau,
                        Phases<Real>* phases, std::size_t begin, std::size_t end) {
  const Real* __restrict w = modes.omega.data();
  const Real* __restrict h = modes.h.data();
  const Real* __restrict hw = modes.h_omega.data();
  const Real* __restrict cr = c.re.data();
  const Real* __restrict ci = c.im.data();
  std::vector<std::array<Real, 4>> parts(mode_blocks(begin, end));
  for (std::size_t b = 0; b < parts.size(); ++b) {
    const std::size_t first = begin + b * mode_block, last = std::min(end, first + mode_block);
    Real s0 = 0, s1 = 0, s2 = 0, s3 = 0;
#pragma omp simd reduction(+ : s0, s1, s2, s3)
    for (std::size_t j = first; j < last; ++j) {
      const Real sn = std::sin(w[j] * tau), cs = std::cos(w[j] * tau);
      if constexpr (keep_phases) {
        phases->cos[j] = cs;
        phases->sin[j] = sn;
      }
      const Real re = cr[j] * cs + ci[j] * sn, im = ci[j] * cs - cr[j] * sn;
      const Real how = h[j] * w[j];
      s0 += hw[j] * re;
      s1 += h[j] * im;
      s2 -= how * re;
      s3 -= how * w[j] * im;
    }
    parts[b] = {s0, s1, s2, s3};
  }
  return ModeSums<Real>{pairwise_sum(parts.data(), parts.size())};
}

// The fast pass (search steps): for double, vectorised libmvec sin/cos (mode_sums_simd.cpp).
template <class Real>
ModeSums<Real> mode_sums(const ModeArrays<Real>& modes, const Amplitudes<Real>& c, Real tau,
                         std::size_t begin, std::size_t end) {
  return jet_sums<false>(modes, c, tau, static_cast<Phases<Real>*>(nullptr), begin, end);
}

// The accurate pass: scalar sin/cos (this is instantiated in ordinary translation units, where
// std::sin/std::cos are glibc's scalar functions), phases kept for rotate_and_kick.
template <class Real>
ModeSums<Real> mode_sums_accurate(const ModeArrays<Real>& modes, const Amplitudes<Real>& c,
                                  Real tau, Phases<Real>& phases, std::size_t begin,
                                  std::size_t end) {
  phases.cos.resize(modes.size());
  phases.sin.resize(modes.size());
  phases.tau = tau;
  return jet_sums<true>(modes, c, tau, &phases, begin, end);
}

// The impulse: C_j <- C_j e^{-i omega_j (phases.tau + delta)} + i speed kick_j over [begin, end),
// with the sums and bounds of the result; no transcendental function.
template <class Real>
KickSums<Real> rotate_and_kick(const ModeArrays<Real>& modes, Amplitudes<Real>& c,
                               const Phases<Real>& phases, Real delta, Real speed,
                               std::size_t begin, std::size_t end) {
  const Real* __restrict w = modes.omega.data();
  const Real* __restrict h = modes.h.data();
  const Real* __restrict hw = modes.h_omega.data();
  const Real* __restrict kick = modes.kick.data();
  const Real* __restrict pc = phases.cos.data();
  const Real* __restrict ps = phases.sin.data();
  Real* __restrict cr = c.re.data();
  Real* __restrict ci = c.im.data();
  std::vector<std::array<Real, 9>> parts(mode_blocks(begin, end));
  for (std::size_t b = 0; b < parts.size(); ++b) {
    const std::size_t first = begin + b * mode_block, last = std::min(end, first + mode_block);
    Real s0 = 0, s1 = 0, s2 = 0, s3 = 0, b0 = 0, b1 = 0, b2 = 0, b3 = 0, e = 0;
#pragma omp simd reduction(+ : s0, s1, s2, s3, b0, b1, b2, b3, e)
    for (std::size_t j = first; j < last; ++j) {
      Real dc, ds;
      small_angle(w[j] * delta, dc, ds);
      const Real cs = pc[j] * dc - ps[j] * ds;
      const Real sn = ps[j] * dc + pc[j] * ds;
      const Real re = cr[j] * cs + ci[j] * sn;
      const Real im = ci[j] * cs - cr[j] * sn + speed * kick[j];
      cr[j] = re;
      ci[j] = im;
      const Real how = h[j] * w[j];
      const Real mag2 = re * re + im * im;
      const Real mag = std::sqrt(mag2);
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
  const std::array<Real, 9> total = pairwise_sum(parts.data(), parts.size());
  KickSums<Real> out;
  for (int k = 0; k < 4; ++k) {
    out.derivative[k] = total[k];
    out.bound[k] = total[4 + k];
  }
  out.energy = total[8];
  return out;
}

// The double fast pass and kick are instantiated in mode_sums_simd.cpp, with vector sin/cos.
#ifndef RESTITUTION_GENERIC_SUMS  // (defined only by experiments comparing the two paths)
extern template ModeSums<double> jet_sums<false, double>(const ModeArrays<double>&,
                                                         const Amplitudes<double>&, double,
                                                         Phases<double>*, std::size_t, std::size_t);
extern template KickSums<double> rotate_and_kick<double>(const ModeArrays<double>&,
                                                         Amplitudes<double>&, const Phases<double>&,
                                                         double, double, std::size_t, std::size_t);
#endif

}  // namespace restitution
