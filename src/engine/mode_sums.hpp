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
// The wall's impulse at speed v (Eq. 11): C_j <- C_j e^{-i omega_j tau} + i v b_j,
// b_j = 2 sqrt(m_1) g_j.
//
// The reference passes (the fast path's fused pass is in fast_pass.hpp):
//   mode_sums           search steps; for double, vectorised libmvec sin/cos (<= 4 ulp)
//   mode_sums_accurate  the jet at an impact; phases kept, for double by double-double cos/sin
//                       (accurate_phases), else scalar sin/cos (<= 1 ulp)
//   rotate_and_kick     the impulse; rotates by the kept phases times e^{-i omega_j delta} for
//                       the small remaining delta, summed as a Taylor series: no transcendental
// Only accurate phases enter the dynamics, so the 4-ulp search never degrades eta (with libmvec
// rotations eta was off by 1.4e-11 at n = 1000: docs/accuracy.md). Sums run in the fixed order
// of mode_blocks.hpp.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <type_traits>

#include "engine/accurate_trig.hpp"
#include "engine/mode_blocks.hpp"
#include "engine/simd.hpp"

namespace restitution::engine {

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

// e^{-i x} for |x| <= kick_series_limit: cos x = 1 - x^2/2 + x^4/24 - x^6/720, sin x = x -
// x^3/6 + x^5/120 - x^7/5040; truncation below x^8/8! = 2.5e-21.
template <class Real>
inline void small_angle(Real x, Real& cs, Real& sn) {
  const Real x2 = x * x;
  cs = 1 - x2 * Real(1.0L / 2) * (1 - x2 * Real(1.0L / 12) * (1 - x2 * Real(1.0L / 30)));
  sn = x * (1 - x2 * Real(1.0L / 6) * (1 - x2 * Real(1.0L / 20) * (1 - x2 * Real(1.0L / 42))));
}

// The accurate pass's phases cos, sin of omega_j tau over [first, last). For double where FMA
// is available: cos_sin_dd, whose product omega_j tau is exact, rounded once, in SIMD lanes (for
// 0 <= omega_j tau < 2^24, checked by the caller: `small`); for long double (the head, and
// extended runs) the x87 series cos_sin_long there; else libm on the rounded product (<= 1 ulp,
// plus the product's rounding: up to 4e-16 of phase at omega tau ~ 6).
template <class Real>
inline void accurate_phases(const Real* __restrict w, Real tau, Real* __restrict pc,
                            Real* __restrict ps, std::size_t first, std::size_t last,
                            [[maybe_unused]] bool small) {
#if defined(__FMA__)
  if constexpr (std::is_same_v<Real, double>) {
    if (small) {
#pragma omp simd
      for (std::size_t j = first; j < last; ++j) {
        double ch, cl, sh, sl;
        cos_sin_dd(w[j], tau, ch, cl, sh, sl);
        pc[j] = ch;
        ps[j] = sh;
      }
      return;
    }
  }
#endif
  if constexpr (std::is_same_v<Real, long double>) {
    if (small) {  // the x87 series (glibc's sinl and cosl reduce any argument beyond pi/4 slowly)
      for (std::size_t j = first; j < last; ++j) cos_sin_long(w[j] * tau, pc[j], ps[j]);
      return;
    }
  }
  for (std::size_t j = first; j < last; ++j) {
    ps[j] = std::sin(w[j] * tau);
    pc[j] = std::cos(w[j] * tau);
  }
}

// The terms of the jet sums over [first, last): from the kept phases, or (the fast pass) with sin
// and cos in the loop, which vectorises with libmvec.
template <bool keep_phases, class Real>
inline std::array<Real, 4> jet_terms(const Real* __restrict w, const Real* __restrict hw,
                                     const Real* __restrict cr, const Real* __restrict ci,
                                     const Real* __restrict pc, const Real* __restrict ps, Real tau,
                                     std::size_t first, std::size_t last) {
  Real s0 = 0, s1 = 0, s2 = 0, s3 = 0;
#pragma omp simd reduction(+ : s0, s1, s2, s3)
  for (std::size_t j = first; j < last; ++j) {
    Real sn, cs;
    if constexpr (keep_phases) {
      cs = pc[j];
      sn = ps[j];
    } else {
      sn = std::sin(w[j] * tau);
      cs = std::cos(w[j] * tau);
    }
    const Real re = cr[j] * cs + ci[j] * sn, im = ci[j] * cs - cr[j] * sn;
    const Real h = hw[j] * w[j], how = h * w[j];
    s0 += hw[j] * re;
    s1 += h * im;
    s2 -= how * re;
    s3 -= how * w[j] * im;
  }
  return {s0, s1, s2, s3};
}

// The jet sums at tau over the modes [begin, end). With keep_phases the phases are computed
// first and stored for rotate_and_kick (the accurate pass, accurate_phases); without, the fast
// pass.
template <bool keep_phases, class Real>
ModeSums<Real> jet_sums(const ModeArrays<Real>& modes, const Amplitudes<Real>& c, Real tau,
                        Phases<Real>* phases, std::size_t begin, std::size_t end) {
  const bool small = tau >= 0 && modes.omega_max * tau < Real(0x1p24);
  const Real* const w = modes.omega.data();
  const Real* const hw = modes.h_omega.data();
  const Real* const cr = c.re.data();
  const Real* const ci = c.im.data();
  Real* const pc = keep_phases ? phases->cos.data() : nullptr;
  Real* const ps = keep_phases ? phases->sin.data() : nullptr;
  const auto body = [=](std::size_t first, std::size_t last) {
    if constexpr (keep_phases) {
      accurate_phases(w, tau, pc, ps, first, last, small);
      return jet_terms<true, Real>(w, hw, cr, ci, pc, ps, tau, first, last);
    } else if constexpr (std::is_same_v<Real, double>) {
      // Whole vectors, then the block's last (< 8) modes as one vector padded with zero modes
      // (omega = 0, C = 0: every term exactly 0). Left to gcc's scalar epilogue they called
      // libm's scalar sin and cos, whose first calls fault in pages of libm.
      const std::size_t whole = first + (last - first) / vec_lanes * vec_lanes;
      std::array<Real, 4> sum =
          jet_terms<false, Real>(w, hw, cr, ci, nullptr, nullptr, tau, first, whole);
      if (whole < last) {
        alignas(64) Real wt[vec_lanes]{}, hwt[vec_lanes]{}, crt[vec_lanes]{}, cit[vec_lanes]{};
        for (std::size_t k = 0; k < last - whole; ++k) {
          wt[k] = w[whole + k];
          hwt[k] = hw[whole + k];
          crt[k] = cr[whole + k];
          cit[k] = ci[whole + k];
        }
        const std::array<Real, 4> rest =
            jet_terms<false, Real>(wt, hwt, crt, cit, nullptr, nullptr, tau, 0, vec_lanes);
        for (int k = 0; k < 4; ++k) sum[k] += rest[k];
      }
      return sum;
    } else {
      return jet_terms<false, Real>(w, hw, cr, ci, nullptr, nullptr, tau, first, last);
    }
  };
  return ModeSums<Real>{block_sum<std::array<Real, 4>>(begin, end, body)};
}

// The fast pass (search steps): for double, vectorised libmvec sin/cos (mode_sums_simd.cpp).
template <class Real>
ModeSums<Real> mode_sums(const ModeArrays<Real>& modes, const Amplitudes<Real>& c, Real tau,
                         std::size_t begin, std::size_t end) {
  return jet_sums<false>(modes, c, tau, static_cast<Phases<Real>*>(nullptr), begin, end);
}

// The accurate pass: phases by accurate_phases (instantiated in ordinary translation units, where
// std::sin/std::cos are glibc's scalar functions), kept for rotate_and_kick.
template <class Real>
ModeSums<Real> mode_sums_accurate(const ModeArrays<Real>& modes, const Amplitudes<Real>& c,
                                  Real tau, Phases<Real>& phases, std::size_t begin,
                                  std::size_t end) {
  phases.cos.resize(modes.size());
  phases.sin.resize(modes.size());
  phases.tau = tau;
  return jet_sums<true>(modes, c, tau, &phases, begin, end);
}

// The impulse: C_j <- C_j e^{-i omega_j (phases.tau + delta)} + i kick_per_h h_j over [begin, end)
// (kick_per_h = 2 m_1 v: the impulse 2 sqrt(m_1) g_j v is 2 m_1 v h_j), with the sums and bounds
// of the result; no transcendental function.
template <class Real>
KickSums<Real> rotate_and_kick(const ModeArrays<Real>& modes, Amplitudes<Real>& c,
                               const Phases<Real>& phases, Real delta, Real kick_per_h,
                               std::size_t begin, std::size_t end) {
  const Real* const w_ = modes.omega.data();
  const Real* const hw_ = modes.h_omega.data();
  const Real* const pc_ = phases.cos.data();
  const Real* const ps_ = phases.sin.data();
  Real* const cr_ = c.re.data();
  Real* const ci_ = c.im.data();
  const auto body = [=](std::size_t first, std::size_t last) {
    const Real* __restrict w = w_;
    const Real* __restrict hw = hw_;
    const Real* __restrict pc = pc_;
    const Real* __restrict ps = ps_;
    Real* __restrict cr = cr_;
    Real* __restrict ci = ci_;
    Real s0 = 0, s1 = 0, s2 = 0, s3 = 0, b0 = 0, b1 = 0, b2 = 0, b3 = 0, e = 0;
#pragma omp simd reduction(+ : s0, s1, s2, s3, b0, b1, b2, b3, e)
    for (std::size_t j = first; j < last; ++j) {
      Real dc, ds;
      small_angle(w[j] * delta, dc, ds);
      const Real cs = pc[j] * dc - ps[j] * ds;
      const Real sn = ps[j] * dc + pc[j] * ds;
      const Real h = hw[j] * w[j], how = h * w[j];
      const Real re = cr[j] * cs + ci[j] * sn;
      const Real im = ci[j] * cs - cr[j] * sn + kick_per_h * h;
      cr[j] = re;
      ci[j] = im;
      const Real mag2 = re * re + im * im;
      const Real mag = std::sqrt(mag2);
      s0 += hw[j] * re;
      s1 += h * im;
      s2 -= how * re;
      s3 -= how * w[j] * im;
      b0 += hw[j] * mag;
      b1 += h * mag;
      b2 += how * mag;
      b3 += how * w[j] * mag;
      e += mag2 / 2;
    }
    return std::array<Real, 9>{s0, s1, s2, s3, b0, b1, b2, b3, e};
  };
  const std::array<Real, 9> total = block_sum<std::array<Real, 9>>(begin, end, body);
  KickSums<Real> out;
  for (int k = 0; k < 4; ++k) {
    out.derivative[k] = total[k];
    out.bound[k] = total[4 + k];
  }
  out.energy = total[8];
  return out;
}

// The double fast pass and kick are instantiated in mode_sums_simd.cpp, where sin and cos are
// libmvec's vector functions.
extern template ModeSums<double> jet_sums<false, double>(const ModeArrays<double>&,
                                                         const Amplitudes<double>&, double,
                                                         Phases<double>*, std::size_t, std::size_t);
extern template KickSums<double> rotate_and_kick<double>(const ModeArrays<double>&,
                                                         Amplitudes<double>&, const Phases<double>&,
                                                         double, double, std::size_t, std::size_t);

}  // namespace restitution::engine
