#include "engine/modal_state.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "restitution/errors.hpp"

namespace restitution::engine {
namespace {

template <class To, class From>
std::array<To, 4> widen(const std::array<From, 4>& a) {
  return {static_cast<To>(a[0]), static_cast<To>(a[1]), static_cast<To>(a[2]),
          static_cast<To>(a[3])};
}

template <class T>
void init_at_rest(Amplitudes<T>& a, Phases<T>& p, std::size_t count) {
  a.re.assign(count, T(0));
  a.im.assign(count, T(0));
  p.cos.assign(count, T(1));  // e^{-i omega 0}: the first impact is at tau = 0
  p.sin.assign(count, T(0));
  p.tau = 0;
}

// Modes in whole SIMD vectors: the head's size, and the double-double head's padding.
constexpr std::size_t whole_vectors(std::size_t modes) {
  return (modes + vec_lanes - 1) / vec_lanes * vec_lanes;
}

constexpr long double factorial(int k) {
  long double f = 1;
  for (int i = 2; i <= k; ++i) f *= i;
  return f;
}

// 1 / k! for k = 0..K+1 (the models' Horner sums multiply by them; x87 divisions are slow).
constexpr std::array<long double, model_order + 2> inverse_factorials() {
  std::array<long double, model_order + 2> f{};
  for (int k = 0; k <= model_order + 1; ++k) f[k] = 1.0L / factorial(k);
  return f;
}
constexpr std::array<long double, model_order + 2> inverse_factorial = inverse_factorials();

// y, y', y'' of sum_k c_k d^k / k! (k = 0..K) by Horner on the factors d / k: y = c_0 + (d / 1)
// (c_1 + (d / 2)(c_2 + ...)), y' the same on c_1.., y'' on c_2..: no coefficients divided by
// factorials to keep per model (in x87, that rescaling was a visible part of a run).
template <class T, class Coeff>
inline void taylor_jet(const Coeff& c, T d, T& y, T& dy, T& d2y) {
  constexpr int K = model_order;
  std::array<T, K + 1> f{};
  for (int k = 1; k <= K; ++k) f[k] = d * (T(1) / T(k));
  y = dy = d2y = static_cast<T>(c[K]);
  for (int k = K - 1; k >= 0; --k) y = static_cast<T>(c[k]) + f[k + 1] * y;
  for (int k = K - 1; k >= 1; --k) dy = static_cast<T>(c[k]) + f[k] * dy;
  for (int k = K - 1; k >= 2; --k) d2y = static_cast<T>(c[k]) + f[k - 1] * d2y;
}

// The head's fast-path impulse in SIMD double-double (kick_head_dd) where the CPU has FMA,
// else in x87 long double (kick_head).
#if defined(__FMA__)
template <class Real>
constexpr bool double_double_head = std::is_same_v<Real, double>;
#else
template <class Real>
constexpr bool double_double_head = false;
#endif

}  // namespace

template <class Real>
ModalState<Real>::ModalState(const Chain& chain, const Spectrum& spectrum, double velocity,
                             std::size_t extended_modes, bool fast_path)
    : omega_(&spectrum.omega) {
  fast_.on = fast_path;
  const std::size_t internal = spectrum.size() - 1;
  // In long double everything already is wide: no separate head.
  if (extended_modes == automatic_head) extended_modes = default_extended_modes(spectrum.size());
  // Whole SIMD vectors (default_extended_modes): the tail then starts on a vector boundary.
  const std::size_t head = std::min(extended_modes, internal);
  head_.size = std::is_same_v<Real, Wide> ? 0 : std::min(internal, whole_vectors(head));
  modes_ = mode_arrays<Real>(spectrum.omega, spectrum.g, 1, internal, chain.masses.front());
  init_at_rest(amp_, phases_, internal);
  head_.modes = mode_arrays<Wide>(spectrum.omega, spectrum.g, 1, head_.size, chain.masses.front());
  init_at_rest(head_.amp, head_.phases, head_.size);
  if constexpr (double_double_head<Real>) {
    DoubleDoubleHead& d = head_.dd;
    const std::size_t padded = whole_vectors(head_.size);
    for (auto* v :
         {&d.w, &d.hw_hi, &d.hw_lo, &d.h_hi, &d.h_lo, &d.re_hi, &d.re_lo, &d.im_hi, &d.im_lo})
      v->assign(padded, 0.0);
    for (std::size_t j = 0; j < head_.size; ++j) {
      const Wide hw = head_.modes.h_omega[j], h = hw * head_.modes.omega[j];  // as kick_head's
      d.w[j] = static_cast<double>(head_.modes.omega[j]);
      split_wide(hw, d.hw_hi[j], d.hw_lo[j]);
      split_wide(h, d.h_hi[j], d.h_lo[j]);
    }
  }
  total_mass_ = static_cast<Wide>(chain.total_mass());
  first_mass_ = static_cast<Wide>(chain.masses.front());
  cm_position_ = 0;
  cm_velocity_ = -static_cast<Wide>(velocity);
}

template <class Real>
Jet<Real> ModalState<Real>::make_jet(const std::array<Wide, 4>& sums, Wide tau) const {
  Jet<Real> j;
  j.y = static_cast<Real>((cm_position_ + cm_velocity_ * tau) + sums[0]);
  j.dy = static_cast<Real>(cm_velocity_ + sums[1]);
  j.d2y = static_cast<Real>(sums[2]);
  j.scale0 = static_cast<Real>(std::abs(cm_position_) + std::abs(cm_velocity_ * tau) + bound_[0]);
  j.scale1 = static_cast<Real>(std::abs(cm_velocity_) + bound_[1]);
  j.scale2 = static_cast<Real>(bound_[2]);
  return j;
}

// A model's jet at tau: the Taylor polynomial and its certified remainder. Model B (about the
// predicted return) where it is as accurate as a pass; for search steps whichever model is
// nearer, within half the predicted interval of its centre.
template <class Real>
bool ModalState<Real>::model_jet(Real tau, bool accurate, Jet<Real>& out, bool& chose_0) const {
  const Wide t = tau;
  const Wide db = t - fast_.model_b.center, da = t - fast_.model_0.center;
  const Wide radius = fast_.model_b.center / 2;  // model 0 covers [0, tau_B / 2], B the rest
  const Model* m = nullptr;
  Wide d = 0;
  if (within_reach(std::abs(db)) ||
      (!accurate && std::abs(db) <= std::abs(da) && std::abs(db) <= radius)) {
    m = &fast_.model_b;
    d = db;
  } else if (!accurate && std::abs(da) <= radius) {
    chose_0 = true;
    if (!fast_.model_0_full) return false;  // its k >= 4 not summed yet (jet completes them)
    m = &fast_.model_0;
    d = da;
  } else {
    return false;
  }
  if (!accurate) return search_jet(*m, static_cast<Real>(d), tau, out);
  Wide y, dy, d2y;
  taylor_jet(m->coeff, d, y, dy, d2y);
  out.y = static_cast<Real>(y);
  out.dy = static_cast<Real>(dy);
  out.d2y = static_cast<Real>(d2y);
  remainders(static_cast<Real>(std::abs(d)), tau, out);
  return true;
}

// A model's certified remainders at distance r from its centre (B_{K+1} r^(K+1-k) / (K+1-k)!
// for y^(k), k = 0..2) and the rounding scales at tau; the coefficients carry eps B_k each and
// sum_k B_k r^k / k! <= B_0 e^{omega_max r}. Bounds, computed in Real (to a few ulps of
// themselves). Returns the growth e^{omega_max r}.
template <class Real>
Real ModalState<Real>::remainders(Real r, Real t, Jet<Real>& out) const {
  constexpr int K = model_order;
  Real rk = 1;
  for (int k = 0; k < K - 1; ++k) rk *= r;  // r^(K-1)
  const Real top = static_cast<Real>(fast_.top_bound);
  out.err2 = top * rk * static_cast<Real>(inverse_factorial[K - 1]);
  out.err1 = top * rk * r * static_cast<Real>(inverse_factorial[K]);
  out.err0 = top * rk * r * r * static_cast<Real>(inverse_factorial[K + 1]);
  const Real growth = exp_upper(static_cast<Real>(modes_.omega_max) * r);
  const Real pos = static_cast<Real>(cm_position_), vel = static_cast<Real>(cm_velocity_);
  out.scale0 = std::abs(pos) + std::abs(vel * t) + static_cast<Real>(bound_[0]) * growth;
  out.scale1 = std::abs(vel) + static_cast<Real>(bound_[1]) * growth;
  out.scale2 = static_cast<Real>(bound_[2]) * growth;
  return growth;
}

// A search step's jet from a model, in Real: Horner on the coefficients rounded to Real, its
// rounding (at most 3K + 3 roundings of terms whose magnitudes sum to at most the scale below,
// plus 2 |V| r for the c.m. part of y) added to the certified errors; e^x bounded by exp_upper.
// (In long double and with std::exp it was a third of a search step.)
template <class Real>
bool ModalState<Real>::search_jet(const Model& m, Real d, Real t, Jet<Real>& out) const {
  constexpr int K = model_order;
  Real y, dy, d2y;
  taylor_jet(m.fast, d, y, dy, d2y);
  const Real r = std::abs(d);
  out.y = y;
  out.dy = dy;
  out.d2y = d2y;
  const Real growth = remainders(r, t, out);
  const Real vel = static_cast<Real>(cm_velocity_);
  // (Per term: the coefficient's rounding, two per Horner step, and the factors d / k.)
  const Real horner = (3 * K + 3) * std::numeric_limits<Real>::epsilon();
  out.err0 += horner * (out.scale0 + 2 * std::abs(vel) * r);
  out.err1 += horner * out.scale1;
  out.err2 += horner * out.scale2;
  // A model is only worth its evaluation where its remainder is small against what it certifies;
  // near a return (y -> 0) only the accurate model B or a real pass decides.
  if (!(out.err0 <= 0.25 * std::abs(out.y) && out.err1 <= 0.25 * std::abs(out.dy) + out.err0))
    return false;
  // Its rounding term too, where the growth makes it more than twice a real pass's: first_return
  // takes y within that term of 0 for the wall's rounding band and certifies only y > -2 e_0
  // there. With omega_max r ~ 27 (cushioned(1001, 0.01), 0.06 after an impact) the term was
  // 1.1 against y = 0.02, and the search stepped over the next impact (fast path 101100
  // impacts, the reference path 791). Near the models' centres, where the returns are
  // decided, growth ~ 1 and nothing changes.
  if (growth > 2) {
    const Real band = std::numeric_limits<Real>::epsilon() * static_cast<Real>(rounding_band);
    const Real e0 = band * out.scale0 + out.err0, e1 = band * out.scale1 + out.err1;
    if (!(e0 <= 0.25 * std::abs(out.y) && e1 <= 0.25 * std::abs(out.dy) + e0)) return false;
  }
  return true;
}

template <class Real>
Jet<Real> ModalState<Real>::jet(Real tau, bool accurate) {
  if (fast_.on && fast_.models) {
    Jet<Real> j;
    bool chose_0 = false;
    if (model_jet(tau, accurate, j, chose_0)) return j;
    if (chose_0) {
      fast_.model_0_used = true;
      if (!fast_.model_0_full) {
        complete_model_0();
        if (model_jet(tau, accurate, j, chose_0)) return j;
      }
    }
  }
  ++passes_;
  const std::size_t n = modes_.size();
  if (!accurate) return make_jet(widen<Wide>(mode_sums(modes_, amp_, tau, 0, n).derivative), tau);
  sync_head();
  std::array<Wide, 4> sums =
      widen<Wide>(mode_sums_accurate(modes_, amp_, tau, phases_, head_.size, n).derivative);
  const std::array<Wide, 4> head =
      mode_sums_accurate(head_.modes, head_.amp, static_cast<Wide>(tau), head_.phases, 0,
                         head_.size)
          .derivative;
  for (int k = 0; k < 4; ++k) sums[k] += head[k];
  return make_jet(sums, tau);
}

template <class Real>
void ModalState<Real>::take_anchor(Real tau_b) {
  // Always fresh phases to ~2x working precision (anchor_pass). An anchor serves every impact
  // of its plateau stretch, so an error in |e^{-i omega tau_B}| scales the amplitudes by the
  // same factor impact after impact; fresh phases carry ~1e-19 or less there. Rotating the old
  // anchor into place by a series would let those errors compound over consecutive anchors
  // (docs/accuracy.md).
  passes_ += 2;  // two sin/cos per mode
  fast_.anchored = true;
  if constexpr (double_double_head<Real>) {  // the double anchor (hi + lo) serves the head too
    anchor_pass(modes_, fast_.anchor, tau_b, 0, modes_.size());
    return;
  }
  anchor_pass(modes_, fast_.anchor, tau_b, head_.size, modes_.size());
  anchor_pass(head_.modes, head_.anchor, static_cast<Wide>(tau_b), 0, head_.size);
  // The head's double anchor (read by its double terms) is the long-double one rounded.
  for (std::size_t j = 0; j < head_.size; ++j) {
    const Wide c = head_.anchor.b_cos[j] + head_.anchor.b_cos_lo[j];
    const Wide s = head_.anchor.b_sin[j] + head_.anchor.b_sin_lo[j];
    split_wide(c, fast_.anchor.b_cos[j], fast_.anchor.b_cos_lo[j]);
    split_wide(s, fast_.anchor.b_sin[j], fast_.anchor.b_sin_lo[j]);
  }
}

template <class Real>
Flight<Real> ModalState<Real>::impact(Real tau, Real speed) {
  const std::size_t n = modes_.size();
  std::array<Wide, 4> sums{};
  // The fast path from the second impact on (the first, at tau = 0, predicts nothing).
  if (fast_.on && tau > 0) {
    // Keep the anchor while this return fell well within model B's reach (the next one will
    // too, on a plateau); else take a new one at this interval, the prediction for the next.
    const bool near =
        fast_.anchored && fast_.models &&
        within_reach(2 * std::abs(static_cast<Wide>(tau) - static_cast<Wide>(fast_.anchor.tau_b)));
    if (!near) take_anchor(tau);
    const Real delta = tau - fast_.anchor.tau_b;
    const Real kick_per_h = 2 * static_cast<Real>(first_mass_) * speed;  // kick_j = 2 m_1 h_j
    // Model 0 in full only if the last flight used it (on a homogeneous chain's plateau the
    // first step from an impact already lands in model B's half, so its five extra sums would
    // be wasted); else complete_model_0 sums its k >= 4 when a search wants it.
    const bool with_0 = fast_.model_0_used;
    fast_.model_0_used = false;
    fast_.model_0_full = with_0;
    const KickModel<Real> tail =
        kick_and_model(modes_, amp_, fast_.anchor, delta, kick_per_h, head_.size, n, true, with_0);
    // The head: its impulse and the sums that need more than double (y, y' at the impact and
    // at tau_B) in double-double (or x87 long double), its other terms from its amplitudes
    // rounded to double.
    std::array<Wide, 4> head_wide;
    if constexpr (double_double_head<Real>) {
      DoubleDoubleHead& d = head_.dd;
      if (!head_.dd_valid) {  // the reference path's impulse moved head_.amp
        for (std::size_t j = 0; j < head_.size; ++j) {
          split_wide(head_.amp.re[j], d.re_hi[j], d.re_lo[j]);
          split_wide(head_.amp.im[j], d.im_hi[j], d.im_lo[j]);
        }
        head_.dd_valid = true;
      }
      head_wide = kick_head_dd(d, fast_.anchor, delta, 2 * first_mass_ * static_cast<Wide>(speed));
      head_.amp_stale = true;  // rounded to long double only when read (sync_head)
    } else {
      head_wide = kick_head(head_.modes, head_.amp, head_.anchor, static_cast<Wide>(delta),
                            2 * first_mass_ * static_cast<Wide>(speed), 0, head_.size);
    }
    mirror_head();
    const KickModel<Real> head =
        kick_and_model(modes_, amp_, fast_.anchor, delta, kick_per_h, 0, head_.size, false, with_0);
    ++passes_;
    for (int k = 0; k < 4; ++k) {
      sums[k] = static_cast<Wide>(tail.derivative[k]) +
                (k < 2 ? head_wide[k] : static_cast<Wide>(head.derivative[k]));
      bound_[k] = static_cast<Wide>(tail.bound[k]) + static_cast<Wide>(head.bound[k]);
    }
    fast_.top_bound = static_cast<Wide>(tail.top_bound) + static_cast<Wide>(head.top_bound);
    fast_.tail_bound = {static_cast<Wide>(tail.bound[0]), static_cast<Wide>(tail.bound[1])};
    for (int k = 0; k <= model_order; ++k) {
      fast_.model_0.coeff[k] = static_cast<Wide>(tail.at_0[k]) +
                               (k < 2 ? head_wide[k] : static_cast<Wide>(head.at_0[k]));
      fast_.model_b.coeff[k] = static_cast<Wide>(tail.at_b[k]) +
                               (k < 2 ? head_wide[2 + k] : static_cast<Wide>(head.at_b[k]));
    }
    fast_.models = true;
  } else {
    // The rotation e^{-i omega_j tau} comes from the phases of the accurate jet at phases_.tau,
    // times a short series in the small rest delta; if they are stale or delta is not small,
    // fresh accurate phases are computed at tau itself.
    Real delta = tau - phases_.tau;
    sync_head();
    if (!(std::abs(modes_.omega_max * delta) <= static_cast<Real>(kick_series_limit))) {
      jet(tau, true);
      delta = 0;
    }
    const KickSums<Real> tail = rotate_and_kick(
        modes_, amp_, phases_, delta, 2 * static_cast<Real>(first_mass_) * speed, head_.size, n);
    const KickSums<Wide> head =
        rotate_and_kick(head_.modes, head_.amp, head_.phases, static_cast<Wide>(delta),
                        2 * first_mass_ * static_cast<Wide>(speed), 0, head_.size);
    head_.dd_valid = false;
    mirror_head();
    ++passes_;
    for (int k = 0; k < 4; ++k) {
      sums[k] = static_cast<Wide>(tail.derivative[k]) + head.derivative[k];
      bound_[k] = static_cast<Wide>(tail.bound[k]) + head.bound[k];
    }
    fast_.models = false;
  }
  return finish_impact(tau, speed, sums);
}

// Whether model B is as accurate as a pass at distance r from its centre: r <= the series limit,
// B_{K+1} r^(K+1) / (K+1)! <= eps B_0 and B_{K+1} r^K / K! <= eps B_1 (finish_impact).
template <class Real>
bool ModalState<Real>::within_reach(Wide r) const {
  if (!(r <= fast_.reach_limit)) return false;
  Wide r8 = r * r;
  r8 *= r8;
  r8 *= r8;
  return r8 <= fast_.reach_pow[1] && r8 * r <= fast_.reach_pow[0];
}

template <class Real>
void ModalState<Real>::round_model(Model& m) {
  for (int k = 0; k <= model_order; ++k) m.fast[k] = static_cast<Real>(m.coeff[k]);
}

// Model 0's k >= 4 from the amplitudes (one pass: the fused one left them out). amp_ holds the
// head rounded to double, as the fused pass reads it for these terms.
template <class Real>
void ModalState<Real>::complete_model_0() {
  ++passes_;
  const auto rest = model_0_sums(modes_, amp_, 0, modes_.size());
  for (int k = 4; k <= model_order; ++k) fast_.model_0.coeff[k] = static_cast<Wide>(rest[k - 4]);
  round_model(fast_.model_0);
  fast_.model_0_full = true;
}

template <class Real>
void ModalState<Real>::mirror_head() {  // the fast passes read the head from amp_
  if constexpr (double_double_head<Real>) {
    if (head_.amp_stale) {  // hi is the double nearest hi + lo
      std::copy_n(head_.dd.re_hi.data(), head_.size, amp_.re.data());
      std::copy_n(head_.dd.im_hi.data(), head_.size, amp_.im.data());
      return;
    }
  }
  for (std::size_t j = 0; j < head_.size; ++j) {
    amp_.re[j] = static_cast<Real>(head_.amp.re[j]);
    amp_.im[j] = static_cast<Real>(head_.amp.im[j]);
  }
}

template <class Real>
void ModalState<Real>::sync_head() const {
  if (!head_.amp_stale) return;
  for (std::size_t j = 0; j < head_.size; ++j) {
    head_.amp.re[j] = static_cast<Wide>(head_.dd.re_hi[j]) + head_.dd.re_lo[j];
    head_.amp.im[j] = static_cast<Wide>(head_.dd.im_hi[j]) + head_.dd.im_lo[j];
  }
  head_.amp_stale = false;
}

template <class Real>
Flight<Real> ModalState<Real>::finish_impact(Real tau, Real speed,
                                             const std::array<Wide, 4>& sums) {
  phases_.tau = std::numeric_limits<Real>::quiet_NaN();  // the reference time moved
  head_.phases.tau = std::numeric_limits<Wide>::quiet_NaN();
  cm_position_ += cm_velocity_ * static_cast<Wide>(tau);
  cm_velocity_ += 2 * first_mass_ * static_cast<Wide>(speed) / total_mass_;
  if (fast_.models) {  // centres 0 and tau_B of the new flight; the c.m. terms added here
    fast_.model_0.center = 0;
    fast_.model_b.center = static_cast<Wide>(fast_.anchor.tau_b);
    for (Model* m : {&fast_.model_0, &fast_.model_b}) {
      m->coeff[0] += cm_position_ + cm_velocity_ * m->center;
      m->coeff[1] += cm_velocity_;
      if (m != &fast_.model_0 || fast_.model_0_full)
        round_model(*m);  // else complete_model_0 does it
    }
    // Model B stands in for an accurate pass where the remainders of y and of y' (which gives
    // the impact speed) are below what such a pass actually errs by: one ulp of the double tail's
    // terms B_0, B_1 (the c.m. and the head are summed in long double and add nothing). The
    // 512-ulp band of first_return.hpp, or an ulp of the O(n) c.m. terms, would be far looser:
    // at n = 10^4 that looser reach cost eta 1e-13. The next impact's series also needs
    // |omega_max delta| <= anchor_series_limit.
    // (The reach is kept as these bounds on r^(K+1) and r^K, compared in within_reach: two
    // 9th and 8th roots per impact cost more than the comparisons.)
    constexpr int K = model_order;
    const Wide eps = static_cast<Wide>(std::numeric_limits<Real>::epsilon());
    fast_.reach_limit =
        static_cast<Wide>(anchor_series_limit) / static_cast<Wide>(modes_.omega_max);
    fast_.reach_pow[0] = fast_.reach_pow[1] = std::numeric_limits<Wide>::infinity();
    if (fast_.top_bound > 0) {
      fast_.reach_pow[0] = factorial(K + 1) * eps * fast_.tail_bound[0] / fast_.top_bound;
      fast_.reach_pow[1] = factorial(K) * eps * fast_.tail_bound[1] / fast_.top_bound;
    }
  }
  Flight<Real> f;
  f.start = make_jet(sums, 0);
  f.bounds.third = static_cast<Real>(bound_[3]);
  if (cm_velocity_ > 0) {
    f.bounds.tau_end =
        static_cast<Real>(receding_time<Real>(bound_[0], cm_position_, cm_velocity_));
  }
  return f;
}

template <class Real>
double ModalState<Real>::amplitude_re(std::size_t j) const noexcept {
  if (j == 0) return 0.0;
  sync_head();
  return j - 1 < head_.size ? static_cast<double>(head_.amp.re[j - 1])
                            : static_cast<double>(amp_.re[j - 1]);
}

template <class Real>
double ModalState<Real>::amplitude_im(std::size_t j) const noexcept {
  if (j == 0) return 0.0;
  sync_head();
  return j - 1 < head_.size ? static_cast<double>(head_.amp.im[j - 1])
                            : static_cast<double>(amp_.im[j - 1]);
}

template <class Real>
double ModalState<Real>::mode_energy(std::size_t j) const noexcept {
  if (j == 0) return static_cast<double>(total_mass_ * cm_velocity_ * cm_velocity_ / 2);
  sync_head();
  const Wide re = j - 1 < head_.size ? head_.amp.re[j - 1] : amp_.re[j - 1];
  const Wide im = j - 1 < head_.size ? head_.amp.im[j - 1] : amp_.im[j - 1];
  return static_cast<double>((re * re + im * im) / 2);
}

template <class Real>
double ModalState<Real>::internal_energy() const noexcept {
  sync_head();
  Wide sum = 0;
  for (std::size_t j = 1; j < size(); ++j) {
    const Wide re = j - 1 < head_.size ? head_.amp.re[j - 1] : amp_.re[j - 1];
    const Wide im = j - 1 < head_.size ? head_.amp.im[j - 1] : amp_.im[j - 1];
    sum += (re * re + im * im) / 2;
  }
  return static_cast<double>(sum);
}

template <class Real>
double ModalState<Real>::total_energy() const noexcept {
  return static_cast<double>(total_mass_ * cm_velocity_ * cm_velocity_ / 2 +
                             static_cast<Wide>(internal_energy()));
}

namespace {

// Field lists for the checkpoint, one per struct; Io is the writer or the reader (transfer()).
template <class Io, class A>
void transfer_amplitudes(Io& io, A& a) {
  io.transfer(a.re);
  io.transfer(a.im);
}
template <class Io, class P>
void transfer_phases(Io& io, P& p) {
  io.transfer(p.cos);
  io.transfer(p.sin);
  io.transfer(p.tau);
}
template <class Io, class A>
void transfer_anchor(Io& io, A& a) {
  io.transfer(a.b_cos);
  io.transfer(a.b_sin);
  io.transfer(a.b_cos_lo);
  io.transfer(a.b_sin_lo);
  io.transfer(a.tau_b);
}

}  // namespace

template <class Real>
template <class Io, class Self>
void ModalState<Real>::transfer(Io& io, Self& s) {
  transfer_amplitudes(io, s.amp_);
  transfer_phases(io, s.phases_);
  io.transfer(s.cm_position_);
  io.transfer(s.cm_velocity_);
  io.transfer(s.bound_);
  io.transfer(s.passes_);
  std::size_t head_size = s.head_.size;  // stored, and on loading checked against this chain
  io.transfer(head_size);
  if (head_size != s.head_.size)
    throw InputError("--resume", "the checkpoint's head does not match this chain");
  transfer_amplitudes(io, s.head_.amp);
  transfer_phases(io, s.head_.phases);
  transfer_anchor(io, s.head_.anchor);
  auto& d = s.head_.dd;
  for (auto* v : {&d.re_hi, &d.re_lo, &d.im_hi, &d.im_lo}) io.transfer(*v);
  io.transfer(s.head_.dd_valid);
  io.transfer(s.head_.amp_stale);
  io.transfer(s.fast_.on);
  io.transfer(s.fast_.anchored);
  transfer_anchor(io, s.fast_.anchor);
  io.transfer(s.fast_.models);
  for (auto* m : {&s.fast_.model_0, &s.fast_.model_b}) {
    io.transfer(m->center);
    io.transfer(m->coeff);
    io.transfer(m->fast);
  }
  io.transfer(s.fast_.model_0_full);
  io.transfer(s.fast_.model_0_used);
  io.transfer(s.fast_.top_bound);
  io.transfer(s.fast_.tail_bound);
  io.transfer(s.fast_.reach_limit);
  io.transfer(s.fast_.reach_pow);
}

template <class Real>
void ModalState<Real>::save(CheckpointWriter& w) const {
  transfer(w, *this);
}

template <class Real>
void ModalState<Real>::load(CheckpointReader& r) {
  // As this chain and these options construct the state: the file's fields must match it.
  const std::size_t internal = modes_.size(), head = head_.size, padded = head_.dd.re_hi.size();
  const bool fast = fast_.on;
  const Wide velocity = -cm_velocity_;
  transfer(r, *this);

  r.require(fast_.on == fast, "the saved state's search is not the one its options name");
  for (const auto* v : {&amp_.re, &amp_.im, &phases_.cos, &phases_.sin})
    r.require_size(*v, internal, "the saved state's per-mode array");
  for (const auto* v : {&head_.amp.re, &head_.amp.im, &head_.phases.cos, &head_.phases.sin})
    r.require_size(*v, head, "the saved state's head array");
  for (const auto* v : {&head_.dd.re_hi, &head_.dd.re_lo, &head_.dd.im_hi, &head_.dd.im_lo})
    r.require_size(*v, padded, "the saved state's double-double head");
  // Anchors are empty until the first is taken, then cover their modes; an anchored state has
  // them (the head's only where it is not carried in double-double).
  const auto check_anchor = [&](const auto& a, std::size_t size, bool needed) {
    const std::size_t have = a.b_cos.size();
    r.require(have == a.b_sin.size() && have == a.b_cos_lo.size() && have == a.b_sin_lo.size() &&
                  (have == size || (have == 0 && !needed)),
              "the saved state's anchor does not cover its modes");
    for (const auto* v : {&a.b_cos, &a.b_sin}) r.require_within(*v, 1.5, "the saved anchor");
    for (const auto* v : {&a.b_cos_lo, &a.b_sin_lo}) r.require_within(*v, 1.5, "the saved anchor");
    r.require(a.tau_b >= 0 && std::isfinite(a.tau_b), "the saved anchor's time is not finite");
  };
  check_anchor(fast_.anchor, internal, fast_.anchored);
  check_anchor(head_.anchor, head, fast_.anchored && !double_double_head<Real>);

  // Magnitudes: every amplitude within the energy the run started with (|C_j|^2 / 2 <= E_0),
  // phases on the unit circle, bounds and model coefficients finite.
  const Wide energy0 = total_mass_ * velocity * velocity / 2;
  const Wide amplitude = std::sqrt(2 * energy0) * Wide(1.001);
  for (const auto* v : {&amp_.re, &amp_.im})
    r.require_within(*v, amplitude, "the saved amplitudes");
  for (const auto* v : {&head_.amp.re, &head_.amp.im})
    r.require_within(*v, amplitude, "the saved head amplitudes");
  for (const auto* v : {&head_.dd.re_hi, &head_.dd.re_lo, &head_.dd.im_hi, &head_.dd.im_lo})
    r.require_within(*v, static_cast<double>(amplitude), "the saved head amplitudes");
  for (const auto* v : {&phases_.cos, &phases_.sin}) r.require_within(*v, 1.5, "the saved phases");
  for (const auto* v : {&head_.phases.cos, &head_.phases.sin})
    r.require_within(*v, 1.5, "the saved phases");
  // (A phase time is NaN where the phases are stale.)
  r.require(!std::isinf(phases_.tau) && !std::isinf(head_.phases.tau),
            "the saved phases' time is infinite");
  r.require_finite(cm_position_, "the saved c.m. position");
  r.require_finite(cm_velocity_, "the saved c.m. velocity");
  Wide energy = total_mass_ * cm_velocity_ * cm_velocity_ / 2;
  for (std::size_t j = 0; j < internal; ++j)
    energy +=
        (static_cast<Wide>(amp_.re[j]) * amp_.re[j] + static_cast<Wide>(amp_.im[j]) * amp_.im[j]) /
        2;
  r.require(energy <= energy0 * Wide(1.001), "the saved state holds more energy than the run had");
  const auto non_negative = [&](const auto& values, const char* what) {
    for (const auto x : values)
      r.require(x >= 0 && !std::isnan(x), std::string(what) + " is negative");
  };
  r.require_finite(bound_, "the saved bounds");
  non_negative(bound_, "a saved bound");
  for (const Model* m : {&fast_.model_0, &fast_.model_b}) {
    r.require_finite(m->center, "a saved model's centre");
    r.require_finite(m->coeff, "a saved model");
    r.require_finite(m->fast, "a saved model");
  }
  r.require_finite(fast_.top_bound, "the saved model bound");
  r.require_finite(fast_.tail_bound, "the saved model bound");
  non_negative(std::array<Wide, 5>{fast_.top_bound, fast_.tail_bound[0], fast_.tail_bound[1],
                                   fast_.reach_pow[0], fast_.reach_pow[1]},
               "a saved model bound");
  // (Reach limits are infinite where the amplitudes vanish.)
  r.require(fast_.reach_limit >= 0 && !std::isnan(fast_.reach_limit),
            "the saved reach is negative");
}

template class ModalState<double>;
template class ModalState<long double>;

}  // namespace restitution::engine
