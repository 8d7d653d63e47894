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
// The passes:
//   mode_sums           search steps; for double, vectorised libmvec sin/cos (<= 4 ulp)
//   mode_sums_accurate  the jet at an impact; phases kept, for double by double-double cos/sin
//                       (accurate_phases), else scalar sin/cos (<= 1 ulp)
//   rotate_and_kick     the impulse; rotates by the kept phases times e^{-i omega_j delta} for
//                       the small remaining delta, summed as a Taylor series: no transcendental
//   anchor_pass         phases at tau_B, a predicted return, to ~2x working precision
//                       (double: vectorised double-double cos/sin; long double: x87 series)
//   kick_and_model      the fast path's one pass per impact: the impulse at tau_B + delta from
//                       the anchor phases and, in the same loop, the Taylor coefficients y^(k)
//                       of the next flight at tau = 0 and tau_B (k = 0..model_order) with the
//                       bound B_{K+1} >= |y^(K+1)| that makes them certified models
//                       (first_return.hpp)
// Only accurate phases enter the dynamics, so the 4-ulp search never degrades eta: measured at
// n = 1000, eta from libmvec rotations was off by 1.4e-11, from accurate ones by 4e-13.
//
// Summation order is fixed: blocks of `mode_block` modes, each summed in order (SIMD lanes for
// double), block sums combined pairwise. Blocks run on OpenMP threads for large n, but neither a
// block's sum nor the pairwise combination depends on which thread ran what, so results are
// bit-identical for any thread count; the rounding error of each sum is at most
// ~(mode_block + log2(blocks) + sin/cos ulps) eps * sum|terms|, inside the band that
// first_return.hpp allows for.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstring>
#if defined(__AVX512F__)
#include <immintrin.h>
#endif
#include <numbers>
#include <type_traits>
#include <vector>

#include "restitution/accurate_trig.hpp"
#include "restitution/aligned_vector.hpp"

namespace restitution {

inline constexpr std::size_t mode_block = 256;
inline constexpr std::size_t vec_lanes = 8;  // doubles per SIMD vector in the explicit loops
// Passes over at least this many blocks (12288 modes) run their blocks on OpenMP threads. Below,
// the fork costs more than the second core gives: measured on the 2-core test machine (whose two
// cores share much of one core's throughput: two single-threaded runs side by side each slow by
// 1.8x), 3000 impacts of the fast path at n = 8200 took 0.105 s on one thread and 0.121 s on two;
// n = 10^4, 0.118 s both; n = 15000, 0.159 / 0.139 s; n = 60000, 0.58 / 0.38 s.
inline constexpr std::size_t parallel_blocks = 48;

template <class Real>
struct ModeArrays {           // constants of the internal modes j >= 2 (index 0 is mode 2)
  aligned_vector<Real> omega;    // omega_j
  // h_j / omega_j, h_j = g_j / sqrt(m_1). Every pass forms h_j as h_omega_j omega_j (one array,
  // 8 bytes a mode, less to stream and to fault in; within 1.5 ulp of g_j / sqrt(m_1), and the
  // same h_j in the impulse and in the sums, so the mapping stays consistent).
  aligned_vector<Real> h_omega;
  Real omega_max = 0;

  std::size_t size() const noexcept { return omega.size(); }
};

template <class Real>
struct Amplitudes {  // C_j = re + i im, internal modes, at the current reference time
  aligned_vector<Real> re, im;
};

template <class Real>
struct Phases {  // cos, sin of omega_j tau at one tau, from mode_sums_accurate
  aligned_vector<Real> cos, sin;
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

// Pairwise sum of per-block partial results, in a fixed order: the first half's sum plus the
// second half's, recursively, left in parts[0] (in place: returning each half's array by value
// copied it at every level, ~2 % of a run at n = 1000).
template <class T>
void pairwise_sum_in_place(T* parts, std::size_t count) {
  if (count <= 1) return;
  const std::size_t half = count / 2;
  pairwise_sum_in_place(parts, half);
  pairwise_sum_in_place(parts + half, count - half);
  for (std::size_t k = 0; k < parts[0].size(); ++k) parts[0][k] += parts[half][k];
}
template <class T>
T pairwise_sum(T* parts, std::size_t count) {  // (overwrites the parts)
  if (count == 0) return T{};
  pairwise_sum_in_place(parts, count);
  return parts[0];
}

inline std::size_t mode_blocks(std::size_t begin, std::size_t end) {
  return (end - begin + mode_block - 1) / mode_block;
}

// The sum over the blocks of [begin, end) of body(first, last) -> std::array, in a fixed order.
template <class Part, class Body>
Part block_sum(std::size_t begin, std::size_t end, const Body& body) {
  const std::size_t blocks = mode_blocks(begin, end);
  // Reused across passes (no allocation per pass); bound by reference here, because inside the
  // parallel region the name would denote each worker thread's own, empty buffer.
  thread_local std::vector<Part> buffer;
  std::vector<Part>& parts = buffer;
  parts.resize(blocks);
  Part* const slot = parts.data();
  const auto run = [&, slot](std::size_t b) {
    const std::size_t first = begin + b * mode_block;
    slot[b] = body(first, std::min(end, first + mode_block));
  };
  if (blocks >= parallel_blocks) {  // (an OpenMP `if` clause would still cost a fork per pass)
#pragma omp parallel for schedule(static)
    for (std::size_t b = 0; b < blocks; ++b) run(b);
  } else {
    for (std::size_t b = 0; b < blocks; ++b) run(b);
  }
  return pairwise_sum(parts.data(), parts.size());
}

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
// plus the product's rounding: up to 4e-16 of phase at omega tau ~ 6). Measured at n = 1000:
// the scalar libm calls were ~3.7 % of a homogeneous run.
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
                                     const Real* __restrict pc, const Real* __restrict ps,
                                     Real tau, std::size_t first, std::size_t last) {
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
      // libm's scalar sin and cos, whose first calls fault in ~5 pages of libm (~11-15 us each
      // on the test VM) for the 7 modes left over at n = 1000.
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

// ---- the fast path ----

inline constexpr int model_order = 8;  // Taylor models of degree K = 8
// Largest |omega_max delta| for kick_and_model's series for e^{-i omega delta}: degree 9,
// truncation below x^10/10! = 2.7e-20.
inline constexpr double anchor_series_limit = 0.05;

// The low halves of the anchor phases: float for double. A low half is below half an ulp of its
// high half, so float keeps it to ~1e-23 absolute, and the pass reads 8 bytes less per mode.
template <class Real>
using AnchorLow = std::conditional_t<std::is_same_v<Real, double>, float, Real>;

template <class Real>
struct Anchor {  // phases e^{-i omega_j tau_B} at a predicted return tau_B
  aligned_vector<Real> b_cos, b_sin;
  // The phases to about twice working precision (b + b_lo): one anchor serves many impacts, so
  // its rounding would otherwise add up coherently, impact after impact (measured: eta off by
  // ~1e-13 at n = 10^4).
  aligned_vector<AnchorLow<Real>> b_cos_lo, b_sin_lo;
  Real tau_b = 0;
};

template <class Real>
struct KickModel {
  std::array<Real, 4> derivative{};  // internal parts of y, y', y'', y''' at tau = 0 (new state)
  std::array<Real, 4> bound{};       // B_0..B_3 as in KickSums
  Real top_bound = 0;                // B_{K+1} = sum_j h_j |C_j| omega_j^K >= |y^(K+1)|
  // Internal y^(k) (k = 0..K) at tau = 0, model 0 (its k < 4 are `derivative`), and at tau_B,
  // model B.
  std::array<Real, model_order + 1> at_0{}, at_b{};
};

// A long double as hi + lo (the anchor's phases: lo a float for double; the double-double
// head: lo a double, which holds it exactly, 64 bits of mantissa in two 53).
template <class Hi, class Lo>
inline void split_wide(long double x, Hi& hi, Lo& lo) {
  hi = static_cast<Hi>(x);
  lo = static_cast<Lo>(x - static_cast<long double>(hi));
}

template <class Real>
void resize_anchor(Anchor<Real>& anchor, std::size_t n) {
  anchor.b_cos.resize(n);
  anchor.b_sin.resize(n);
  anchor.b_cos_lo.resize(n);
  anchor.b_sin_lo.resize(n);
}

// Phases at tau_b over [begin, end), split into hi + lo: for double by cos_sin_dd where FMA is
// available (x < 2^24), else cos and sin in long double. Measured at n = 1000: 5 us per anchor
// pass against 65 us for the x87 series, which took ~10 % of a homogeneous run.
template <class Real>
void anchor_pass(const ModeArrays<Real>& modes, Anchor<Real>& anchor, Real tau_b, std::size_t begin,
                 std::size_t end) {
  using Low = AnchorLow<Real>;
  resize_anchor(anchor, modes.size());
  anchor.tau_b = tau_b;
  const Real* w = modes.omega.data();
  Real* bc = anchor.b_cos.data();
  Real* bs = anchor.b_sin.data();
  Low* bcl = anchor.b_cos_lo.data();
  Low* bsl = anchor.b_sin_lo.data();
  const long double tb = tau_b;
#if defined(__FMA__)
  if constexpr (std::is_same_v<Real, double>) {
    // Vectorised double-double phases (cos_sin_dd); the rare x >= 2^24 (stiff chains, long
    // flights) go through long double below.
    const double t = tau_b;
    const auto big =
        block_sum<std::array<int, 1>>(begin, end, [=](std::size_t first, std::size_t last) {
          const double* __restrict wr = w;
          double* __restrict c = bc;
          double* __restrict sn = bs;
          Low* __restrict c_lo = bcl;
          Low* __restrict s_lo = bsl;
          const double tt = t;  // (a local: the closure's copy would be reloaded after each store)
          int count = 0;
#pragma omp simd reduction(+ : count)
          for (std::size_t j = first; j < last; ++j) {
            double ch, cl, sh, sl;
            cos_sin_dd(wr[j], tt, ch, cl, sh, sl);
            c[j] = ch;
            c_lo[j] = static_cast<Low>(cl);
            sn[j] = sh;
            s_lo[j] = static_cast<Low>(sl);
            count += wr[j] * tt < 0x1p24 ? 0 : 1;
          }
          return std::array<int, 1>{count};
        });
    if (big[0] == 0) return;
  }
#endif
  block_sum<std::array<Real, 1>>(begin, end, [=](std::size_t first, std::size_t last) {
    for (std::size_t j = first; j < last; ++j) {
#if defined(__FMA__)
      if (std::is_same_v<Real, double> && w[j] * tau_b < 0x1p24) continue;  // done above
#endif
      const long double wj = w[j];
      long double c, s;
      if (wj * tb < 0x1p24L) {
        cos_sin_long(wj * tb, c, s);
      } else {
        c = std::cos(wj * tb);
        s = std::sin(wj * tb);
      }
      split_wide(c, bc[j], bcl[j]);
      split_wide(s, bs[j], bsl[j]);
    }
    return std::array<Real, 1>{};
  });
}

// ---- explicit SIMD for the fused pass ----
// gcc keeps `omp simd` reduction variables in stack arrays when a loop has many of them (the
// kick loop has 15: ~90 stack accesses per iteration in its code), so the double kick loop is
// written with GCC vector types instead: 8 lanes (one AVX-512 register, two AVX2 ones), each
// lane a fixed subsequence of the block, the lanes summed pairwise in a fixed order at the end.
// The arithmetic per mode is the scalar path's (`kick_step` serves both).
using Vec8 = double __attribute__((vector_size(64)));
using Vec8f = float __attribute__((vector_size(32)));

// (Templates, so that translation units built without AVX-512, which include this header but use
// no vector code, emit none of it: a Vec8 in a function signature changes the ABI there.)
template <class T>  // double or float
inline Vec8 load8(const T* p) {
  if constexpr (std::is_same_v<T, float>) {
#if defined(__AVX512F__)
    // One vcvtps2pd zmm: gcc splits __builtin_convertvector into two ymm halves and an insert
    // (four instructions per load, a tenth of the fused pass's arithmetic).
    return reinterpret_cast<Vec8>(_mm512_maskz_cvtps_pd(0xff, _mm256_loadu_ps(p)));
#else
    Vec8f v;
    std::memcpy(&v, p, sizeof v);
    return __builtin_convertvector(v, Vec8);
#endif
  } else {
    Vec8 v;
    std::memcpy(&v, p, sizeof v);
    return v;
  }
}
template <class V>
inline void store8(double* p, V v) {
  std::memcpy(p, &v, sizeof v);
}
template <class V>
inline double lane_sum(V v) {  // pairwise, fixed order
  return ((v[0] + v[1]) + (v[2] + v[3])) + ((v[4] + v[5]) + (v[6] + v[7]));
}
// The lane sums of 8 vectors at once: lane i of the result is v[i]'s, added in the fixed order
// ((x0 + x4) + (x2 + x6)) + ((x1 + x5) + (x3 + x7)), by three levels of two shuffles and one
// add (21 instructions for all 8; lane_sum takes ~14 for one). The fused pass ends each block
// of 256 modes with 23 sums: one at a time they were ~10 % of its instructions.
template <class V>  // (the result by reference: a 64-byte vector returned by value would change
                    // the ABI of translation units built without AVX-512 that include this)
[[gnu::always_inline]] inline void lane_sums8(const std::array<V, 8>& v, V& sums) {
  using Index = long long __attribute__((vector_size(64)));
  std::array<V, 4> s;
  for (int i = 0; i < 4; ++i) {  // halves: [a0+a4 .. a3+a7, b0+b4 .. b3+b7]
    const V a = v[2 * i], b = v[2 * i + 1];
    s[i] = __builtin_shuffle(a, b, Index{0, 1, 2, 3, 8, 9, 10, 11}) +
           __builtin_shuffle(a, b, Index{4, 5, 6, 7, 12, 13, 14, 15});
  }
  std::array<V, 2> t;
  for (int i = 0; i < 2; ++i) {  // quarters: pairs of lanes, four vectors' worth
    const V a = s[2 * i], b = s[2 * i + 1];
    t[i] = __builtin_shuffle(a, b, Index{0, 1, 4, 5, 8, 9, 12, 13}) +
           __builtin_shuffle(a, b, Index{2, 3, 6, 7, 10, 11, 14, 15});
  }
  sums = __builtin_shuffle(t[0], t[1], Index{0, 2, 4, 6, 8, 10, 12, 14}) +
         __builtin_shuffle(t[0], t[1], Index{1, 3, 5, 7, 9, 11, 13, 15});
}
template <class T>
inline T abs_of(T x) {
  // For vectors, clear the sign bits: one `and` (a compare and blend cost three instructions).
  if constexpr (std::is_same_v<T, Vec8>) {
    using Bits = long long __attribute__((vector_size(64)));
    return reinterpret_cast<Vec8>(reinterpret_cast<Bits>(x) & 0x7fffffffffffffffLL);
  } else {
    return std::abs(x);
  }
}
template <class T>
inline T max_of(T a, T b) {
  if constexpr (std::is_same_v<T, Vec8>) return a > b ? a : b;
  else return std::max(a, b);
}
template <class T>
inline T min_of(T a, T b) {
  if constexpr (std::is_same_v<T, Vec8>) return a < b ? a : b;
  else return std::min(a, b);
}

template <class T>
struct KickTerms {                 // the fused pass's sums over modes, one accumulator each
  T s0{}, s1{}, s2{}, s3{};        // y and its first 3 derivatives at tau = 0 (signed)
  T b0{}, b1{}, b2{}, b3{};        // B_0..B_3
  T top{};                         // B_{K+1}
  T a4{}, a5{}, a6{}, a7{}, a8{};  // model 0's k = 4..8, before the signs s_k
  T m0{}, m1{}, m2{}, m3{}, m4{}, m5{}, m6{}, m7{}, m8{};  // model B's k = 0..8, before s_k
};

// One mode (or 8 lanes of modes) of the impulse, C <- C e^{-i omega (tau_B + delta)} + i
// kick_per_h h; S is the scalar type.
template <class S, class T>
inline void kick_rotate(T w, T h, T bc, T bs, T cl, T sl, T& cr, T& ci, S delta, S kick_per_h) {
  // e^{-i x} = 1 + (cm1 - i ds) for |x| <= anchor_series_limit, cm1 = cos x - 1 kept apart
  // from the 1: degree-9 series, Horner in x^2 on the coefficients +-1/k! (one multiply-add per
  // term). Their rounding (an ulp of each coefficient) errs by ~eps x^2 in cm1 and eps x in ds,
  // which enter C only through r1 cm1 and i1 ds: below an ulp of C.
  const T x = w * delta, x2 = x * x;
  constexpr S c2 = static_cast<S>(-1.0L / 2), c4 = static_cast<S>(1.0L / 24),
              c6 = static_cast<S>(-1.0L / 720), c8 = static_cast<S>(1.0L / 40320);
  constexpr S s3 = static_cast<S>(-1.0L / 6), s5 = static_cast<S>(1.0L / 120),
              s7 = static_cast<S>(-1.0L / 5040), s9 = static_cast<S>(1.0L / 362880);
  const T cm1 = x2 * (c2 + x2 * (c4 + x2 * (c6 + x2 * c8)));
  const T ds = x + x * (x2 * (s3 + x2 * (s5 + x2 * (s7 + x2 * s9))));
  // C e^{-i omega (tau_B + delta)}: first the anchor phase b + b_lo, applied to C itself, then
  // 1 + (cm1 - i ds). Why in this order: on a plateau delta repeats, impact after impact, to ~12
  // digits, so a rotation factor formed first (cos, sin of tau_B + delta rounded to double, or
  // cos delta rounded next to 1) would carry the same modulus error 1 + O(eps) at every impact,
  // and every |C_j| would drift coherently. Here each rounding depends on C, which changes at
  // every impact, and the factor's own error is O(eps x). Measured at n = 3 10^4, eta against
  // the long-double run: 2.4e-12 with the factor formed first, 1.8e-12 this way (the reference
  // path: 1.2e-12; README "Accuracy").
  const T r1 = (cr * bc + ci * bs) + (cr * cl + ci * sl);
  const T i1 = (ci * bc - cr * bs) + (ci * cl - cr * sl);
  const T re = r1 + (r1 * cm1 + i1 * ds);
  const T im = i1 + (i1 * cm1 - r1 * ds) + kick_per_h * h;
  cr = re;
  ci = im;
}

// The impulse of one mode (or 8 lanes) and its terms in the sums; with apply_kick false, C is
// taken as already kicked (the long-double head, kick_head) and only the terms are summed; with
// model_0 false, model 0's k = 4..8 are left out (model_0_sums gives them if a search wants them).
template <bool apply_kick, bool model_0, class S, class T>
inline void kick_step(T w, T h, T hw, T bc, T bs, T cl, T sl, T& cr, T& ci, S delta, S kick_per_h,
                      KickTerms<T>& a) {
  if constexpr (apply_kick) kick_rotate(w, h, bc, bs, cl, sl, cr, ci, delta, kick_per_h);
  const T re = cr, im = ci;
  const T w2 = w * w;
  // p_k = h omega^(k-1), the weight of the k-th derivative.
  const T p2 = h * w, p3 = p2 * w, p4 = p2 * w2, p5 = p3 * w2, p6 = p4 * w2, p7 = p5 * w2,
          p8 = p6 * w2;
  // The bounds need only an upper bound of |C_j|: hypot(a, b) <= max + (sqrt 2 - 1) min,
  // within 8%, where a vector square root would cost a fifth of the whole pass.
  const T ar = abs_of(re), ai = abs_of(im);
  const T mag = max_of(ar, ai) + static_cast<S>(0.41421356237309515) * min_of(ar, ai);
  a.s0 += hw * re;
  a.s1 += h * im;
  a.s2 -= p2 * re;
  a.s3 -= p3 * im;
  if constexpr (model_0) {
    a.a4 += p4 * re;
    a.a5 += p5 * im;
    a.a6 += p6 * re;
    a.a7 += p7 * im;
    a.a8 += p8 * re;
  }
  a.b0 += hw * mag;
  a.b1 += h * mag;
  a.b2 += p2 * mag;
  a.b3 += p3 * mag;
  a.top += p8 * w * mag;  // h omega^8 |C|
  // Model B: y^(k) at tau_B from C e^{-i omega tau_B}, on the same weights p_k (p_0 = h / omega,
  // p_1 = h). The anchor's high half suffices here: its error (half an ulp of the phase) is what
  // an accurate pass's own sin/cos err by (<= 1 ulp), and model B stands in for such a pass. The
  // impulse needs the low half (kick_rotate: there the error would recur at every impact).
  // Measured: n = 1000 2.66 ms vs 2.82 ms (best of 96); eta from the long-double run at seven
  // velocities 0.5 .. 1.6e-13 (with the low half 0.4 .. 1.6e-13), n = 10^4 and 3 10^4 from the
  // reference path 6.5e-14, 0.2e-14, 2.4e-13, 2.4e-13 (with it 6.1e-14, 2.7e-14, 2.6e-13, 1.5e-13).
  const T rb = re * bc + im * bs;
  const T ib = im * bc - re * bs;
  a.m0 += hw * rb;
  a.m1 += h * ib;
  a.m2 += p2 * rb;
  a.m3 += p3 * ib;
  a.m4 += p4 * rb;
  a.m5 += p5 * ib;
  a.m6 += p6 * rb;
  a.m7 += p7 * ib;
  a.m8 += p8 * rb;
}

// The sign s_k of the k-th derivative of Re[u e^{-i omega tau}] in terms of omega^k (a, b):
// +, +, -, -, +, +, ... (see kick_and_model).
template <class Real>
constexpr Real derivative_sign(int k) {
  return (k % 4 == 0 || k % 4 == 1) ? Real(1) : Real(-1);
}

// The long-double head's impulse (modal_state.cpp), as kick_and_model's, and of its sums only
// those that need long double: y, y' at tau = 0 and model B's y, y' at tau_B (the impact time
// and speed: there the head's O(n) terms cancel). The head's other terms (higher derivatives,
// bounds, energy) come from its amplitudes rounded to double, kick_and_model with apply_kick
// false, where they err no more than the double tail's own terms.
template <class Real>
std::array<Real, 4> kick_head(const ModeArrays<Real>& modes, Amplitudes<Real>& c,
                              const Anchor<Real>& anchor, Real delta, Real kick_per_h,
                              std::size_t begin, std::size_t end) {
  Real s0 = 0, s1 = 0, mb0 = 0, mb1 = 0;
  for (std::size_t j = begin; j < end; ++j) {
    const Real w = modes.omega[j], hw = modes.h_omega[j], h = hw * w;
    const Real bc = anchor.b_cos[j], bs = anchor.b_sin[j];
    const Real cl = anchor.b_cos_lo[j], sl = anchor.b_sin_lo[j];
    Real re = c.re[j], im = c.im[j];
    kick_rotate(w, h, bc, bs, cl, sl, re, im, delta, kick_per_h);
    c.re[j] = re;
    c.im[j] = im;
    s0 += hw * re;
    s1 += h * im;
    mb0 += hw * ((re * bc + im * bs) + (re * cl + im * sl));
    mb1 += h * ((im * bc - re * bs) + (im * cl - re * sl));
  }
  return {s0, s1, mb0, mb1};
}

// The head as kick_head_dd keeps it: modes [0, head), padded with zero modes (omega = h = 0,
// C = 0, which stay 0 and add 0) to whole vectors; amplitudes hi + lo.
struct DoubleDoubleHead {
  aligned_vector<double> w, hw_hi, hw_lo, h_hi, h_lo, re_hi, re_lo, im_hi, im_lo;
  std::size_t size() const noexcept { return w.size(); }  // a multiple of vec_lanes
};

#if defined(__FMA__)
// ---- the head's impulse in double-double, 8 modes per SIMD vector ----
// Replaces kick_head's x87 loop (~12 % of a homogeneous run at n = 1000, whose head is 8
// modes) with the same arithmetic on pairs hi + lo of doubles: every step to ~2^-100 instead of
// long double's 2^-64; the amplitudes stay pairs between impacts (ModalState keeps their
// long-double rounding for everything else).

// One vector of head modes: kick_rotate's impulse (the same series and order: anchor phase
// first, then 1 + (cm1 - i ds)) and the four long-double sums' terms.
template <class T>
[[gnu::always_inline]] inline void head_step(T w, DD<T> hw, DD<T> h, DD<T> bc, DD<T> bs, DD<T>& cr,
                                             DD<T>& ci, double delta, DD<T> kick,
                                             std::array<DD<T>, 4>& sum) {
  const DD<T> x = exact_product(w, T{} + delta);
  const DD<T> x2 = x * x;
  // cm1 = -x^2/2 + x^4/24 - ...: the leading term exact, the rest (below 2.6e-5 x^2 for
  // |x| <= anchor_series_limit) in double. ds = x - x^3 (1/6 - x^2/120 + ...) likewise.
  const T u = x2.hi;
  const T tc = u * (1.0 / 24 + u * (-1.0 / 720 + u * (1.0 / 40320)));
  const DD<T> cm1 = DD<T>{x2.hi * -0.5, x2.lo * -0.5} + exact_product(x2.hi, tc);
  const T ts = u * (1.0 / 120 + u * (-1.0 / 5040 + u * (1.0 / 362880)));
  const DD<T> sixth{T{} - 0x1.5555555555555p-3, T{} - 0x1.5555555555555p-57};  // -1/6
  const DD<T> ds = x + (x * x2) * (sixth + DD<T>{ts, T{}});
  const DD<T> r1 = cr * bc + ci * bs, i1 = ci * bc - cr * bs;
  cr = r1 + (r1 * cm1 + i1 * ds);
  ci = i1 + (i1 * cm1 - r1 * ds) + kick * h;
  sum[0] = sum[0] + hw * cr;
  sum[1] = sum[1] + h * ci;
  sum[2] = sum[2] + hw * (cr * bc + ci * bs);
  sum[3] = sum[3] + h * (ci * bc - cr * bs);
}

// The head's impulse and its sums y, y' at tau = 0 and at tau_B (kick_head's), the anchor read
// as hi + float lo from the double one. The lanes' sums are added in long double, in a fixed
// order (as kick_head's).
inline std::array<long double, 4> kick_head_dd(DoubleDoubleHead& head, const Anchor<double>& anchor,
                                               double delta, long double kick_per_h) {
  std::array<DD<Vec8>, 4> sum{};
  const double kick_hi = static_cast<double>(kick_per_h);
  const DD<Vec8> kick{Vec8{} + kick_hi,
                      Vec8{} + static_cast<double>(kick_per_h - static_cast<long double>(kick_hi))};
  for (std::size_t j = 0; j < head.size(); j += vec_lanes) {
    DD<Vec8> cr{load8(&head.re_hi[j]), load8(&head.re_lo[j])};
    DD<Vec8> ci{load8(&head.im_hi[j]), load8(&head.im_lo[j])};
    head_step<Vec8>(load8(&head.w[j]), {load8(&head.hw_hi[j]), load8(&head.hw_lo[j])},
                    {load8(&head.h_hi[j]), load8(&head.h_lo[j])},
                    {load8(&anchor.b_cos[j]), load8(&anchor.b_cos_lo[j])},
                    {load8(&anchor.b_sin[j]), load8(&anchor.b_sin_lo[j])}, cr, ci, delta, kick,
                    sum);
    store8(&head.re_hi[j], cr.hi);
    store8(&head.re_lo[j], cr.lo);
    store8(&head.im_hi[j], ci.hi);
    store8(&head.im_lo[j], ci.lo);
  }
  std::array<long double, 4> out{};
  for (int i = 0; i < 4; ++i) {
    long double lane[vec_lanes];
    for (std::size_t k = 0; k < vec_lanes; ++k)
      lane[k] = static_cast<long double>(sum[i].hi[k]) + sum[i].lo[k];
    out[i] =
        ((lane[0] + lane[1]) + (lane[2] + lane[3])) + ((lane[4] + lane[5]) + (lane[6] + lane[7]));
  }
  return out;
}
#endif

// C_j <- C_j e^{-i omega_j (tau_B + delta)} + i speed kick_j, and the next flight's models:
// model 0 about the impact (tau = 0), which needs no phases, and model B about tau_B.
// `kick_per_h` = 2 m_1 speed: kick_j = 2 sqrt(m_1) g_j = 2 m_1 h_j, so no kick array is read.
// With u = (h/omega) C e^{-i omega tau_c} = a + i b, the k-th derivative at tau_c is
// Re[u (-i omega)^k] = s_k omega^k (a for even k, b for odd k), s_k = +, +, -, -, +, +, ...
template <class Real>
KickModel<Real> kick_and_model(const ModeArrays<Real>& modes, Amplitudes<Real>& c,
                               const Anchor<Real>& anchor, Real delta, Real kick_per_h,
                               std::size_t begin, std::size_t end, bool apply_kick, bool model_0) {
  using Low = AnchorLow<Real>;
  constexpr int K = model_order;
  // sums at 0 (model 0's k < 4), B_0..B_3, B_{K+1}, model 0's k = 4..K, model B
  constexpr int N = 4 + 4 + 1 + (K - 3) + (K + 1);
  constexpr int at_0_rest = 9, at_b = at_0_rest + K - 3;
  const Real* const w_ = modes.omega.data();
  const Real* const hw_ = modes.h_omega.data();
  const Real* const bc_ = anchor.b_cos.data();
  const Real* const bs_ = anchor.b_sin.data();
  const Low* const bcl_ = anchor.b_cos_lo.data();
  const Low* const bsl_ = anchor.b_sin_lo.data();
  Real* const cr_ = c.re.data();
  Real* const ci_ = c.im.data();
  const auto body = [=](std::size_t first, std::size_t last) {
    // One loop: the impulse, its sums and bounds, model B (reading the anchor already loaded for
    // the impulse, on the same powers p_k) and, if asked, model 0's k >= 4. It was two (model B
    // in a second loop over the block, re-reading C, omega and the anchor); fused, with model 0
    // left out, a homogeneous n = 1000 run took 2.84 ms against 3.18 ms (best of 96, one
    // thread); with model 0 in, 5 more accumulators spill registers (3.03 ms). h is formed as
    // (h / omega) omega, within an ulp of the stored h: one array fewer to stream (the pass is
    // bandwidth-bound at large n; measured 6% faster at n = 10^5). The pointers are restrict
    // locals of `terms`: captured by reference, gcc reloaded them through the closure at every
    // iteration.
    KickTerms<Real> a;
    // kick, with_0: std::bool_constant<apply_kick>, std::bool_constant<model_0>. Inlined into
    // the block's body: called, it left its sums in memory as scalars for the caller to reload
    // as vectors (a store-forwarding stall: ~4 % of a run at n = 1000 in the caller).
    const auto terms = [=, &a](auto kick, auto with_0) __attribute__((always_inline)) {
      constexpr bool do_kick = decltype(kick)::value, do_0 = decltype(with_0)::value;
      const Real* __restrict w = w_;
      const Real* __restrict hw = hw_;
      const Real* __restrict bc = bc_;
      const Real* __restrict bs = bs_;
      const Low* __restrict bcl = bcl_;
      const Low* __restrict bsl = bsl_;
      Real* __restrict cr = cr_;
      Real* __restrict ci = ci_;
      std::size_t j = first;
      if constexpr (std::is_same_v<Real, double>) {
        KickTerms<Vec8> v;
        for (; j + vec_lanes <= last; j += vec_lanes) {
          Vec8 re = load8(cr + j), im = load8(ci + j);
          const Vec8 wv = load8(w + j), hwv = load8(hw + j);
          kick_step<do_kick, do_0, double>(wv, hwv * wv, hwv, load8(bc + j), load8(bs + j),
                                     load8(bcl + j), load8(bsl + j), re, im, delta, kick_per_h, v);
          if constexpr (do_kick) {
            store8(cr + j, re);
            store8(ci + j, im);
          }
        }
        if (j < last) {
          // The block's last (< 8) modes as one vector padded with zero modes (omega = h = 0,
          // C = 0 and a zero anchor: every term and the impulse are exactly 0). In the scalar
          // loop below, the 7 left over at n = 1000 cost ~2.5 % of a run.
          const std::size_t m = last - j;
          alignas(64) double wt[vec_lanes]{}, hwt[vec_lanes]{}, bct[vec_lanes]{},
              bst[vec_lanes]{}, crt[vec_lanes]{}, cit[vec_lanes]{};
          alignas(32) Low clt[vec_lanes]{}, slt[vec_lanes]{};
          for (std::size_t k = 0; k < m; ++k) {
            wt[k] = w[j + k];
            hwt[k] = hw[j + k];
            bct[k] = bc[j + k];
            bst[k] = bs[j + k];
            clt[k] = bcl[j + k];
            slt[k] = bsl[j + k];
            crt[k] = cr[j + k];
            cit[k] = ci[j + k];
          }
          Vec8 re = load8(crt), im = load8(cit);
          const Vec8 wv = load8(wt), hwv = load8(hwt);
          kick_step<do_kick, do_0, double>(wv, hwv * wv, hwv, load8(bct), load8(bst), load8(clt),
                                           load8(slt), re, im, delta, kick_per_h, v);
          if constexpr (do_kick) {
            store8(crt, re);
            store8(cit, im);
            for (std::size_t k = 0; k < m; ++k) {
              cr[j + k] = crt[k];
              ci[j + k] = cit[k];
            }
          }
          j = last;
        }
        Vec8 g0, g1, g2;
        lane_sums8<Vec8>({v.s0, v.s1, v.s2, v.s3, v.b0, v.b1, v.b2, v.b3}, g0);
        lane_sums8<Vec8>({v.top, v.a4, v.a5, v.a6, v.a7, v.a8, v.m0, v.m1}, g1);
        lane_sums8<Vec8>({v.m2, v.m3, v.m4, v.m5, v.m6, v.m7, v.m8, Vec8{}}, g2);
        a = {g0[0], g0[1], g0[2], g0[3], g0[4], g0[5], g0[6], g0[7], g1[0], g1[1], g1[2], g1[3],
             g1[4], g1[5], g1[6], g1[7], g2[0], g2[1], g2[2], g2[3], g2[4], g2[5], g2[6]};
      }
      for (; j < last; ++j) {  // (long double: the whole block)
        kick_step<do_kick, do_0, Real>(w[j], hw[j] * w[j], hw[j], bc[j], bs[j],
                                 static_cast<Real>(bcl[j]), static_cast<Real>(bsl[j]), cr[j], ci[j],
                                 delta, kick_per_h, a);
      }
    };
    if (apply_kick && model_0) {
      terms(std::true_type{}, std::true_type{});
    } else if (apply_kick) {
      terms(std::true_type{}, std::false_type{});
    } else if (model_0) {
      terms(std::false_type{}, std::true_type{});
    } else {
      terms(std::false_type{}, std::false_type{});
    }
    return std::array<Real, N>{a.s0, a.s1, a.s2, a.s3, a.b0, a.b1, a.b2, a.b3, a.top, a.a4, a.a5,
                               a.a6, a.a7, a.a8, a.m0, a.m1, a.m2, a.m3, a.m4, a.m5, a.m6, a.m7,
                               a.m8};
  };
  const std::array<Real, N> t = block_sum<std::array<Real, N>>(begin, end, body);
  KickModel<Real> out;
  for (int k = 0; k < 4; ++k) {
    out.derivative[k] = t[k];
    out.bound[k] = t[4 + k];
    out.at_0[k] = t[k];  // (s2, s3 were summed with their signs)
  }
  out.top_bound = t[8];
  for (int k = 4; k <= K; ++k) out.at_0[k] = derivative_sign<Real>(k) * t[at_0_rest + k - 4];
  for (int k = 0; k <= K; ++k) out.at_b[k] = derivative_sign<Real>(k) * t[at_b + k];
  return out;
}

// Model 0's y^(k), k = 4..K, of the amplitudes (after an impact, tau = 0), with their signs s_k:
// what kick_and_model leaves out with model_0 false, summed as it would (block_sum, fixed order).
template <class Real>
std::array<Real, model_order - 3> model_0_sums(const ModeArrays<Real>& modes,
                                               const Amplitudes<Real>& c, std::size_t begin,
                                               std::size_t end) {
  constexpr int K = model_order;
  using Part = std::array<Real, K - 3>;
  const Real* const w_ = modes.omega.data();
  const Real* const hw_ = modes.h_omega.data();
  const Real* const cr_ = c.re.data();
  const Real* const ci_ = c.im.data();
  const auto body = [=](std::size_t first, std::size_t last) {
    const Real* __restrict w = w_;
    const Real* __restrict hw = hw_;
    const Real* __restrict cr = cr_;
    const Real* __restrict ci = ci_;
    Real a4 = 0, a5 = 0, a6 = 0, a7 = 0, a8 = 0;
#pragma omp simd reduction(+ : a4, a5, a6, a7, a8)
    for (std::size_t j = first; j < last; ++j) {
      // The weights p_k = h omega^(k-1) formed as kick_step forms them.
      const Real wj = w[j], w2 = wj * wj, p2 = hw[j] * wj * wj, p3 = p2 * wj;
      const Real p4 = p2 * w2, p5 = p3 * w2, p6 = p4 * w2, p7 = p5 * w2, p8 = p6 * w2;
      a4 += p4 * cr[j];
      a5 += p5 * ci[j];
      a6 += p6 * cr[j];
      a7 += p7 * ci[j];
      a8 += p8 * cr[j];
    }
    return Part{a4, a5, a6, a7, a8};
  };
  Part out = block_sum<Part>(begin, end, body);
  for (int k = 4; k <= K; ++k) out[k - 4] *= derivative_sign<Real>(k);
  return out;
}

// Whether this build's double anchors are double-double (cos_sin_dd: the library was built with
// FMA, e.g. -march=native) rather than long double.
bool anchor_phases_double_double() noexcept;

// The double fast pass, kick, anchor and fused kick are instantiated in mode_sums_simd.cpp (built
// for this machine's CPU, -march=native: the anchor's double-double phases need its FMA).
#ifndef RESTITUTION_GENERIC_SUMS  // (defined only by experiments comparing the two paths)
extern template ModeSums<double> jet_sums<false, double>(const ModeArrays<double>&,
                                                         const Amplitudes<double>&, double,
                                                         Phases<double>*, std::size_t, std::size_t);
extern template KickSums<double> rotate_and_kick<double>(const ModeArrays<double>&,
                                                         Amplitudes<double>&, const Phases<double>&,
                                                         double, double, std::size_t, std::size_t);
extern template void anchor_pass<double>(const ModeArrays<double>&, Anchor<double>&, double,
                                         std::size_t, std::size_t);
extern template KickModel<double> kick_and_model<double>(const ModeArrays<double>&,
                                                         Amplitudes<double>&, const Anchor<double>&,
                                                         double, double, std::size_t, std::size_t,
                                                         bool, bool);
extern template std::array<double, model_order - 3> model_0_sums<double>(const ModeArrays<double>&,
                                                                          const Amplitudes<double>&,
                                                                          std::size_t, std::size_t);
#endif

}  // namespace restitution
