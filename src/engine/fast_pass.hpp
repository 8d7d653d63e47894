#pragma once
// The fast path's passes (modal_state.hpp): on a plateau (paper Sec. III) the next return is near
// the last interval tau_B, so the state keeps anchor phases e^{-i omega_j tau_B}, and one fused
// pass per impact applies the impulse at tau_B + delta (Eq. 11) without sin/cos and builds, in the
// same loop, the Taylor coefficients y^(k) of the next flight at tau = 0 and tau_B
// (k = 0..model_order) with the bound B_{K+1} >= |y^(K+1)| that makes them certified models
// (first_return.hpp).
//
//   anchor_pass     phases at tau_B to ~2x working precision (double: vectorised double-double
//                   cos/sin; long double: x87 series)
//   kick_and_model  the impulse from the anchor phases, its sums and bounds, models 0 and B
//   model_0_sums    model 0's k >= 4 when a search asks for them
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <type_traits>

#include "engine/accurate_trig.hpp"
#include "engine/mode_blocks.hpp"
#include "engine/simd.hpp"

namespace restitution::engine {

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
  // its rounding would otherwise add up coherently, impact after impact (docs/performance.md).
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
// available (x < 2^24, vectorised; an order of magnitude faster than the x87 series), else cos
// and sin in long double.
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
  // every impact, and the factor's own error is O(eps x) (docs/accuracy.md).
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
    // the impulse, on the same powers p_k) and, if asked, model 0's k >= 4 (with them, 5 more
    // accumulators spill registers: hence model_0 false by default). h is formed as
    // (h / omega) omega, within an ulp of the stored h: one array fewer to stream, and the pass
    // is bandwidth-bound at large n. The pointers are restrict locals of `terms`: captured by
    // reference, gcc reloaded them through the closure at every iteration.
    KickTerms<Real> a;
    // kick, with_0: std::bool_constant<apply_kick>, std::bool_constant<model_0>. Inlined into
    // the block's body: called, it left its sums in memory as scalars for the caller to reload
    // as vectors (a store-forwarding stall).
    const auto terms = [ =, &a ](auto kick, auto with_0) __attribute__((always_inline)) {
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
                                           load8(bcl + j), load8(bsl + j), re, im, delta,
                                           kick_per_h, v);
          if constexpr (do_kick) {
            store8(cr + j, re);
            store8(ci + j, im);
          }
        }
        if (j < last) {
          // The block's last (< 8) modes as one vector padded with zero modes (omega = h = 0,
          // C = 0 and a zero anchor: every term and the impulse are exactly 0), not the scalar
          // loop below.
          const std::size_t m = last - j;
          alignas(64) double wt[vec_lanes]{}, hwt[vec_lanes]{}, bct[vec_lanes]{}, bst[vec_lanes]{},
              crt[vec_lanes]{}, cit[vec_lanes]{};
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
                                       static_cast<Real>(bcl[j]), static_cast<Real>(bsl[j]), cr[j],
                                       ci[j], delta, kick_per_h, a);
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
    return std::array<Real, N>{a.s0,  a.s1, a.s2, a.s3, a.b0, a.b1, a.b2, a.b3,
                               a.top, a.a4, a.a5, a.a6, a.a7, a.a8, a.m0, a.m1,
                               a.m2,  a.m3, a.m4, a.m5, a.m6, a.m7, a.m8};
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

// The double passes are instantiated in mode_sums_simd.cpp, built with the machine's FMA (the
// anchor's double-double phases need it).
extern template void anchor_pass<double>(const ModeArrays<double>&, Anchor<double>&, double,
                                         std::size_t, std::size_t);
extern template KickModel<double> kick_and_model<double>(const ModeArrays<double>&,
                                                         Amplitudes<double>&, const Anchor<double>&,
                                                         double, double, std::size_t, std::size_t,
                                                         bool, bool);
extern template std::array<double, model_order - 3> model_0_sums<double>(const ModeArrays<double>&,
                                                                         const Amplitudes<double>&,
                                                                         std::size_t, std::size_t);

}  // namespace restitution::engine
