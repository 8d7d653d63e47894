#pragma once
// The fast path's impulse on the long-double head (modal_state.hpp): the c.m. and the lowest
// internal modes, whose O(n) terms in y_1 cancel at an impact, carried beyond double. Where the
// CPU has FMA, in SIMD double-double (kick_head_dd: hi + lo pairs, every step to ~2^-100); else
// in x87 long double (kick_head).
#include <array>
#include <cstddef>

#include "engine/accurate_trig.hpp"
#include "engine/fast_pass.hpp"
#include "engine/mode_blocks.hpp"
#include "engine/simd.hpp"

namespace restitution::engine {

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
// kick_head's arithmetic on pairs hi + lo of doubles, in SIMD: every step to ~2^-100 instead of
// long double's 2^-64, and much faster than the x87 loop; the amplitudes stay pairs between
// impacts (ModalState keeps their long-double rounding for everything else).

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

}  // namespace restitution::engine
