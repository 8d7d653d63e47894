#include "restitution/modal_state.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace restitution {
namespace {

template <class To, class From>
std::array<To, 4> widen(const std::array<From, 4>& a) {
  return {static_cast<To>(a[0]), static_cast<To>(a[1]), static_cast<To>(a[2]),
          static_cast<To>(a[3])};
}

template <class T>
void init_modes(ModeArrays<T>& m, const Spectrum& spectrum, std::size_t count, double first_mass) {
  const T root_m1 = std::sqrt(static_cast<T>(first_mass));
  m.omega.resize(count);
  m.h.resize(count);
  m.h_omega.resize(count);
  m.kick.resize(count);
  for (std::size_t j = 0; j < count; ++j) {
    const T w = static_cast<T>(spectrum.omega[j + 1]);
    const T g = static_cast<T>(spectrum.g[j + 1]);
    m.omega[j] = w;
    m.h[j] = g / root_m1;
    m.h_omega[j] = g / root_m1 / w;
    m.kick[j] = 2 * root_m1 * g;
  }
  m.omega_max = count > 0 ? static_cast<T>(spectrum.omega.back()) : T(0);
}

template <class T>
void init_at_rest(Amplitudes<T>& a, Phases<T>& p, std::size_t count) {
  a.re.assign(count, T(0));
  a.im.assign(count, T(0));
  p.cos.assign(count, T(1));  // e^{-i omega 0}: the first impact is at tau = 0
  p.sin.assign(count, T(0));
  p.tau = 0;
}

}  // namespace

template <class Real>
ModalState<Real>::ModalState(const Chain& chain, const Spectrum& spectrum, double velocity,
                             std::size_t extended_modes)
    : omega_(spectrum.omega) {
  const std::size_t internal = spectrum.size() - 1;
  // In long double everything already is wide: no separate head.
  head_ = std::is_same_v<Real, Wide> ? 0 : std::min(extended_modes, internal);
  init_modes(modes_, spectrum, internal, chain.masses.front());
  init_at_rest(amp_, phases_, internal);
  init_modes(head_modes_, spectrum, head_, chain.masses.front());
  init_at_rest(head_amp_, head_phases_, head_);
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

template <class Real>
Jet<Real> ModalState<Real>::jet(Real tau, bool accurate) {
  const std::size_t n = modes_.size();
  if (!accurate) return make_jet(widen<Wide>(mode_sums(modes_, amp_, tau, 0, n).derivative), tau);
  std::array<Wide, 4> sums =
      widen<Wide>(mode_sums_accurate(modes_, amp_, tau, phases_, head_, n).derivative);
  const std::array<Wide, 4> head =
      mode_sums_accurate(head_modes_, head_amp_, static_cast<Wide>(tau), head_phases_, 0, head_)
          .derivative;
  for (int k = 0; k < 4; ++k) sums[k] += head[k];
  return make_jet(sums, tau);
}

template <class Real>
Flight<Real> ModalState<Real>::impact(Real tau, Real speed) {
  const std::size_t n = modes_.size();
  // The rotation e^{-i omega_j tau} comes from the phases of the accurate jet at phases_.tau,
  // times a short series in the small rest delta; if they are stale or delta is not small,
  // fresh accurate phases are computed at tau itself.
  Real delta = tau - phases_.tau;
  if (!(std::abs(modes_.omega_max * delta) <= static_cast<Real>(kick_series_limit))) {
    jet(tau, true);
    delta = 0;
  }
  const KickSums<Real> tail = rotate_and_kick(modes_, amp_, phases_, delta, speed, head_, n);
  const KickSums<Wide> head =
      rotate_and_kick(head_modes_, head_amp_, head_phases_, static_cast<Wide>(delta),
                      static_cast<Wide>(speed), 0, head_);
  for (std::size_t j = 0; j < head_; ++j) {  // the fast passes read the head from amp_
    amp_.re[j] = static_cast<Real>(head_amp_.re[j]);
    amp_.im[j] = static_cast<Real>(head_amp_.im[j]);
  }
  phases_.tau = std::numeric_limits<Real>::quiet_NaN();  // the reference time moved
  head_phases_.tau = std::numeric_limits<Wide>::quiet_NaN();
  cm_position_ += cm_velocity_ * static_cast<Wide>(tau);
  cm_velocity_ += 2 * first_mass_ * static_cast<Wide>(speed) / total_mass_;
  std::array<Wide, 4> sums{};
  for (int k = 0; k < 4; ++k) {
    sums[k] = static_cast<Wide>(tail.derivative[k]) + head.derivative[k];
    bound_[k] = static_cast<Wide>(tail.bound[k]) + head.bound[k];
  }
  Flight<Real> f;
  f.start = make_jet(sums, 0);
  f.bounds.third = static_cast<Real>(bound_[3]);
  // y_1(tau) >= Y + V tau - B_0 for all tau: with V > 0 nothing can touch after (B_0 - Y) / V.
  // The margin covers the rounding of B_0 and Y.
  if (cm_velocity_ > 0) {
    const Wide eps =
        static_cast<Wide>(std::numeric_limits<Real>::epsilon()) * static_cast<Wide>(rounding_band);
    const Wide reach = bound_[0] * (1 + eps) + eps * std::abs(cm_position_);
    f.bounds.tau_end = static_cast<Real>(std::max(Wide(0), (reach - cm_position_) / cm_velocity_));
  }
  return f;
}

template <class Real>
double ModalState<Real>::amplitude_re(std::size_t j) const noexcept {
  if (j == 0) return 0.0;
  return j - 1 < head_ ? static_cast<double>(head_amp_.re[j - 1])
                       : static_cast<double>(amp_.re[j - 1]);
}

template <class Real>
double ModalState<Real>::amplitude_im(std::size_t j) const noexcept {
  if (j == 0) return 0.0;
  return j - 1 < head_ ? static_cast<double>(head_amp_.im[j - 1])
                       : static_cast<double>(amp_.im[j - 1]);
}

template <class Real>
double ModalState<Real>::mode_energy(std::size_t j) const noexcept {
  if (j == 0) return static_cast<double>(total_mass_ * cm_velocity_ * cm_velocity_ / 2);
  const Wide re = j - 1 < head_ ? head_amp_.re[j - 1] : amp_.re[j - 1];
  const Wide im = j - 1 < head_ ? head_amp_.im[j - 1] : amp_.im[j - 1];
  return static_cast<double>((re * re + im * im) / 2);
}

template <class Real>
double ModalState<Real>::internal_energy() const noexcept {
  Wide sum = 0;
  for (std::size_t j = 1; j < size(); ++j) {
    const Wide re = j - 1 < head_ ? head_amp_.re[j - 1] : amp_.re[j - 1];
    const Wide im = j - 1 < head_ ? head_amp_.im[j - 1] : amp_.im[j - 1];
    sum += (re * re + im * im) / 2;
  }
  return static_cast<double>(sum);
}

template <class Real>
double ModalState<Real>::total_energy() const noexcept {
  return static_cast<double>(total_mass_ * cm_velocity_ * cm_velocity_ / 2 +
                             static_cast<Wide>(internal_energy()));
}

template class ModalState<double>;
template class ModalState<long double>;

}  // namespace restitution
