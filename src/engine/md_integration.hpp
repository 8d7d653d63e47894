#pragma once
// The MD integrators of md.hpp, templated on the bond evaluator: struct-of-arrays loops over
// particles (tensions, then accelerations), wall crossings located inside the step so that each
// integrator keeps its order.
//
// The state is the displacements u_i = x_i - i a, not the positions: a bond's stretch is then
// u_{i+1} - u_i, to relative rounding however small the motion is against the spacing (from
// positions, x_{i+1} - x_i - a keeps only the digits of the motion above eps n a, and MD's eta
// would depend on v and a), and the wall is at u_1 = x_1 = 0. Positions are formed only for
// observers.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "engine/bonds.hpp"
#include "restitution/chain.hpp"
#include "restitution/md.hpp"
#include "restitution/observer.hpp"

namespace restitution::engine {

// A start other than the paper's (a thermal state, thermal.hpp): displacements and velocities.
struct MdStart {
  std::vector<double> u, v;
};

// The options with their automatic values filled in (md.hpp); InputError for bad ones.
MdOptions resolved(const Chain& chain, const MdOptions& options);

template <class Bond>
class Integration {
 public:
  Integration(const Chain& chain, const Bond& bond, const MdOptions& opt, Observer* observer)
      : chain_(chain), bond_(bond), opt_(opt), observer_(observer), n_(chain.size()), view_(*this) {
    u_.assign(n_, 0.0);
    v_.assign(n_, -opt.velocity);
    a_.assign(n_, 0.0);
    tension_.assign(n_ + 1, 0.0);  // tension_[i + 1] = bond i; tension_[0] = tension_[n] = 0
    inv_mass_.resize(n_);
    for (std::size_t i = 0; i < n_; ++i) inv_mass_[i] = 1.0 / chain.masses[i];
    mass_ = chain.total_mass();
    energy0_ = 0.5 * mass_ * opt.velocity * opt.velocity;
    if constexpr (Bond::linear) compliance_ = first_particle_compliance(chain);
    const double m_max = *std::max_element(chain.masses.begin(), chain.masses.end());
    const double k_min = *std::min_element(chain.springs.begin(), chain.springs.end());
    quiet_span_ = 2.0 * static_cast<double>(n_) * std::sqrt(m_max / k_min);
    result_.n = n_;
    result_.dt = opt.dt;
    result_.duration = opt.duration;
    result_.impact_rule = opt.impact;
  }

  void start_from(const MdStart& start) {
    u_ = start.u;
    v_ = start.v;
    energy0_ = energy();
  }

  MdResult run() {
    accelerations();
    track_contact();  // a soft wall's first contact starts at t = 0
    const double dt = opt_.dt;
    const std::size_t sample_every = steps_between_samples();
    if (observer_) observer_->on_start(view_);
    if (sample_every) observer_->on_sample(view_);
    while (true) {
      // The well runs to exactly `duration`: the last step is shortened to land on it.
      const double h = opt_.wall == WallKind::well ? std::min(dt, opt_.duration - time_) : dt;
      if (opt_.integrator == Integrator::velocity_verlet) {
        verlet_step(h);
      } else if (opt_.integrator == Integrator::yoshida4) {
        yoshida_step(h);
      } else {
        euler_cromer_step(h);
      }
      ++result_.steps;
      // A step beyond the stability limit, or a bond that gives way, shows first in particle 1.
      if (!std::isfinite(u_[0]) || !std::isfinite(v_[0])) {
        result_.stop_reason = StopReason::unstable;
        break;
      }
      track_contact();
      if (result_.steps % opt_.energy_every == 0 && !sample_energy()) {
        result_.stop_reason = StopReason::unstable;
        break;
      }
      if (observer_ && result_.steps % 512 == 0 && !observer_->keep_going(view_)) {
        result_.stop_reason = StopReason::interrupted;
        break;
      }
      if (sample_every && result_.steps % sample_every == 0) observer_->on_sample(view_);
      if (opt_.wall == WallKind::well) {
        if (time_ >= opt_.duration * (1.0 - 1e-15)) {
          result_.stop_reason = StopReason::duration;
          break;
        }
      } else if (result_.steps % opt_.end_check_every == 0 && no_further_contact()) {
        result_.stop_reason = StopReason::receded;
        break;
      } else if (!Bond::linear && result_.steps % opt_.end_check_every == 0 && quiet()) {
        result_.stop_reason = StopReason::quiet;
        break;
      } else if (time_ >= opt_.duration || result_.steps >= max_md_steps) {
        result_.stop_reason = StopReason::horizon;
        break;
      }
    }
    if (!sample_energy() && result_.stop_reason != StopReason::interrupted)
      result_.stop_reason = StopReason::unstable;
    finish();
    if (observer_) observer_->on_finish(view_);
    return result_;
  }

 private:
  const Chain& chain_;
  const Bond& bond_;
  const MdOptions& opt_;
  Observer* observer_;
  std::size_t n_;

  // What an observer sees: the particles now.
  class ParticleView final : public State {
   public:
    explicit ParticleView(const Integration& run) : run_(run) {}
    double time() const noexcept override { return run_.time_; }
    std::size_t size() const noexcept override { return run_.n_; }
    double cm_position() const noexcept override { return run_.cm_position(); }
    double cm_velocity() const noexcept override { return run_.cm_velocity(); }
    double internal_energy() const noexcept override {
      const double v = run_.cm_velocity();
      return run_.energy() - 0.5 * run_.mass_ * v * v;
    }
    std::span<const double> positions() const noexcept override {
      run_.positions_.resize(run_.n_);
      for (std::size_t i = 0; i < run_.n_; ++i)
        run_.positions_[i] = run_.u_[i] + static_cast<double>(i) * run_.chain_.spacing;
      return run_.positions_;
    }
    std::span<const double> velocities() const noexcept override { return run_.v_; }

   private:
    const Integration& run_;
  } view_;

  std::size_t steps_between_samples() const {
    const double interval = observer_ ? observer_->sample_interval() : 0.0;
    if (!(interval > 0)) return 0;
    return static_cast<std::size_t>(std::max(1.0, std::round(interval / opt_.dt)));
  }
  std::vector<double> u_, v_, a_, tension_, inv_mass_;
  mutable std::vector<double> positions_;  // x_i = u_i + i a, for observers
  double mass_ = 0, energy0_ = 0, compliance_ = 0, time_ = 0, quiet_span_ = 0;
  bool in_contact_ = false;
  double last_contact_end_ = 0;
  MdResult result_;

  // side_: which branch of the soft wall's force law a Yoshida step uses (-1: by x_1's sign).
  int side_ = -1;

  double wall_force(double x1) const {
    if (opt_.wall == WallKind::well ||
        (opt_.wall == WallKind::soft && (side_ < 0 ? x1 < 0.0 : side_ == 1)))
      return -opt_.zeta * x1;
    return 0.0;
  }
  double wall_energy(double x1) const {
    if (opt_.wall == WallKind::well || (opt_.wall == WallKind::soft && x1 < 0.0))
      return 0.5 * opt_.zeta * x1 * x1;
    return 0.0;
  }

  // Two vectorisable loops: tensions, then a_i = (tau_i - tau_{i-1}) / m_i.
  void accelerations() {
    double* __restrict t = tension_.data();
    const double* __restrict u = u_.data();
    for (std::size_t i = 0; i + 1 < n_; ++i) t[i + 1] = bond_.tension(i, u[i + 1] - u[i]);
    double* __restrict a = a_.data();
    const double* __restrict im = inv_mass_.data();
    for (std::size_t i = 0; i < n_; ++i) a[i] = (t[i + 1] - t[i]) * im[i];
    a[0] += wall_force(u[0]) * im[0];
  }

  void drift_and_kick(double h) {  // v += h/2 a; u += h v
    double* __restrict u = u_.data();
    double* __restrict v = v_.data();
    const double* __restrict a = a_.data();
    const double half = 0.5 * h;
    for (std::size_t i = 0; i < n_; ++i) {
      v[i] += half * a[i];
      u[i] += h * v[i];
    }
  }

  void kick(double h) {  // v += h a
    double* __restrict v = v_.data();
    const double* __restrict a = a_.data();
    for (std::size_t i = 0; i < n_; ++i) v[i] += h * a[i];
  }

  void verlet_substep(double h) {
    drift_and_kick(h);
    accelerations();
    kick(0.5 * h);
  }

  void verlet_step(double dt) {
    // Verlet's own position of particle 1 after a step s is x_1 + s v_1 + s^2 a_1 / 2.
    const double a1 = a_[0];
    if (cut_at_crossing(
            dt, [&](double s) { return u_[0] + s * v_[0] + 0.5 * s * s * a1; },
            [&](double s) { verlet_substep(s); })) {
      return;
    }
    verlet_substep(dt);
    time_ += dt;
    reflect_at_step_end();
  }

  // Yoshida's composition: Verlet steps w h, (1 - 2 w) h, w h; the middle one goes back in time,
  // so its stages leave the interval [t, t + h]. Each step therefore uses one branch of the soft
  // wall's force law throughout (side_, smooth on that side), and a crossing of x_1 = 0 within the
  // step is located on the composed map itself: s in (0, h] with x_1(Phi_s) = 0, by regula falsi
  // on trial steps from the saved state. The step is cut there, as in cut_at_crossing, which
  // keeps the order 4 (fitted in tests/test_md.cpp).
  static constexpr double yoshida_w = 1.3512071919596576;  // 1 / (2 - 2^(1/3))

  void yoshida_substeps(double h) {
    verlet_substep(yoshida_w * h);
    verlet_substep((1.0 - 2.0 * yoshida_w) * h);
    verlet_substep(yoshida_w * h);
  }

  void yoshida_step(double dt) {
    const bool events = opt_.impact == ImpactRule::located && opt_.wall != WallKind::well;
    if (!events) {
      yoshida_substeps(dt);
      time_ += dt;
      reflect_at_step_end();
      return;
    }
    const bool inside = opt_.wall == WallKind::soft && touching();
    if (side_ != (inside ? 1 : 0)) {  // a new branch: its accelerations
      side_ = inside ? 1 : 0;
      accelerations();
    }
    // A step moves x_1 by about dt |v_1| + dt^2 |a_1| / 2: only near the wall can it cross.
    const double reach = 8.0 * (dt * std::abs(v_[0]) + dt * dt * std::abs(a_[0])) + 1e-300;
    if (std::abs(u_[0]) > reach) {
      yoshida_substeps(dt);
      time_ += dt;
      return;
    }
    saved_u_ = u_;
    saved_v_ = v_;
    saved_a_ = a_;
    // f(s) = x_1 after a step s, signed so that f(0) >= 0 and a crossing is f < 0.
    const double sign = inside ? -1.0 : 1.0;
    const auto trial = [&](double s) {
      u_ = saved_u_;
      v_ = saved_v_;
      a_ = saved_a_;
      yoshida_substeps(s);
      return sign * u_[0];
    };
    double f_hi = trial(dt);
    if (f_hi >= 0.0 && !(inside && f_hi == 0.0)) {
      time_ += dt;
      return;  // no crossing: the trial step is the step
    }
    double lo = 0.0, hi = dt, f_lo = sign * saved_u_[0];
    int stuck = 0;  // Illinois: halve the weight of an end that stays put
    for (int it = 0; it < 100 && hi - lo > 4e-16 * dt; ++it) {
      double s = f_lo - f_hi > 0.0 ? lo + (hi - lo) * f_lo / (f_lo - f_hi) : 0.5 * (lo + hi);
      if (!(s > lo && s < hi)) s = 0.5 * (lo + hi);
      const double f = trial(s);
      if (f >= 0.0) {
        lo = s;
        f_lo = f;
        if (stuck < 0) f_hi *= 0.5;
        stuck = stuck < 0 ? stuck - 1 : -1;
      } else {
        hi = s;
        f_hi = f;
        if (stuck > 0) f_lo *= 0.5;
        stuck = stuck > 0 ? stuck + 1 : 1;
      }
    }
    if (lo > 0.0) {
      trial(lo);
    } else {
      u_ = saved_u_;
      v_ = saved_v_;
      a_ = saved_a_;
    }
    time_ += lo;
    u_[0] = 0.0;  // on the wall (the root, to rounding)
    if (opt_.wall == WallKind::hard) {
      reflect(time_);
    } else {
      side_ = inside ? 0 : 1;  // the other branch from here
      accelerations();
    }
  }
  std::vector<double> saved_u_, saved_v_, saved_a_;

  // With located events: if the integrator's own x_1(s) crosses 0 within this step (into the
  // wall, or out of a soft wall), take the step only to the crossing, put x_1 on the wall and
  // reflect (hard) or just go on with the other force law (soft). Keeps the integrator's order.
  template <class Position, class Substep>
  bool cut_at_crossing(double dt, Position x1, Substep substep) {
    if (opt_.impact != ImpactRule::located || opt_.wall == WallKind::well) return false;
    const bool outside = opt_.wall == WallKind::hard || !touching();  // a hard wall has no inside
    const double end = x1(dt);
    if (outside ? end >= 0.0 : (opt_.wall == WallKind::hard || end < 0.0)) return false;
    const double s = outside ? crossing(x1, dt) : crossing([&](double u) { return -x1(u); }, dt);
    if (s > 0.0) substep(s);
    time_ += s;
    u_[0] = 0.0;  // on the wall (the polynomial root, to rounding)
    if (opt_.wall == WallKind::hard) reflect(time_);
    return true;
  }

  bool touching() const { return u_[0] < 0.0 || (u_[0] == 0.0 && v_[0] < 0.0); }

  void reflect_at_step_end() {
    if (opt_.wall == WallKind::hard && opt_.impact == ImpactRule::step_end && u_[0] < 0.0) {
      u_[0] = -u_[0];  // the paper's reflection at the end of the step
      reflect(time_);
    }
  }

  void euler_cromer_step(double dt) {
    // Euler-Cromer's own position of particle 1 after a step s is x_1 + s v_1 + s^2 a_1.
    const double a1 = (bond_.tension(0, u_[1] - u_[0]) + wall_force(u_[0])) / chain_.masses[0];
    if (cut_at_crossing(
            dt, [&](double s) { return u_[0] + s * v_[0] + s * s * a1; },
            [&](double s) { euler_cromer_substep(s); })) {
      return;
    }
    euler_cromer_substep(dt);
    time_ += dt;
    reflect_at_step_end();
  }

  // The first s in [0, h] where f changes sign, given f(0) >= 0 > f(h) (bisection to rounding).
  template <class F>
  static double crossing(F&& f, double h) {
    double lo = 0.0, hi = h;
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      if (mid <= lo || mid >= hi) break;
      (f(mid) >= 0.0 ? lo : hi) = mid;
    }
    return lo;
  }

  void euler_cromer_substep(double dt) {
    // a from the current u; v += dt a; u += dt v (one fused loop after the tensions).
    double* __restrict t = tension_.data();
    double* __restrict u = u_.data();
    double* __restrict v = v_.data();
    const double* __restrict im = inv_mass_.data();
    for (std::size_t i = 0; i + 1 < n_; ++i) t[i + 1] = bond_.tension(i, u[i + 1] - u[i]);
    const double a0 = (t[1] - t[0] + wall_force(u[0])) * im[0];
    v[0] += dt * a0;
    u[0] += dt * v[0];
    for (std::size_t i = 1; i < n_; ++i) {
      v[i] += dt * (t[i + 1] - t[i]) * im[i];
      u[i] += dt * v[i];
    }
  }

  void reflect(double when) {
    const double speed = -v_[0];
    v_[0] = -v_[0];
    record_contact(when, speed);
  }

  void record_contact(double when, double speed) {
    result_.impact_times.push_back(when);
    result_.impact_speeds.push_back(speed);
    if (observer_) observer_->on_impact({result_.impact_times.size(), when, speed}, view_);
  }

  void track_contact() {
    if (opt_.wall == WallKind::hard) return;
    const bool now = touching();
    if (now && !in_contact_) record_contact(time_, -v_[0]);
    if (!now && in_contact_) last_contact_end_ = time_;
    in_contact_ = now;
  }

  double energy() const {
    long double kinetic = 0, potential = 0;
    for (std::size_t i = 0; i < n_; ++i) kinetic += 0.5L * chain_.masses[i] * v_[i] * v_[i];
    for (std::size_t i = 0; i + 1 < n_; ++i) potential += bond_.energy(i, u_[i + 1] - u_[i]);
    return static_cast<double>(kinetic + potential + wall_energy(u_[0]));
  }

  // Records the drift; false when the energy is no longer finite or has drifted by more than
  // its own size (an integration that far off describes no collision).
  bool sample_energy() {
    const double drift = std::abs(energy() / energy0_ - 1.0);
    if (!std::isfinite(drift)) {
      result_.energy_drift = std::numeric_limits<double>::infinity();
      return false;
    }
    result_.energy_drift = std::max(result_.energy_drift, drift);
    return drift <= 1.0;
  }

  double cm_position() const {  // Y = sum m_i u_i / M
    long double moment = 0;
    for (std::size_t i = 0; i < n_; ++i) moment += chain_.masses[i] * u_[i];
    return static_cast<double>(moment / mass_);
  }

  double cm_velocity() const {
    long double p = 0;
    for (std::size_t i = 0; i < n_; ++i) p += chain_.masses[i] * v_[i];
    return static_cast<double>(p / mass_);
  }

  // x_1 >= Y + V t - R for the free chain, R = sqrt(2 E_int C / m_1) (md.hpp).
  bool no_further_contact() const {
    if constexpr (!Bond::linear) {
      if (u_[0] <= 0.0 || result_.impact_times.empty()) return false;
      if constexpr (Bond::contact_only) {
        if (v_[0] <= 0.0) return false;
        // Free beads: every bond open and the velocities increasing along the chain keep every
        // gap growing and particle 1 moving away, forever.
        for (std::size_t i = 0; i + 1 < n_; ++i) {
          if (u_[i + 1] - u_[i] < 0.0 || v_[i + 1] < v_[i]) return false;
        }
        return true;
      } else {
        return bounded_bonds_receded();
      }
    } else {
      if (u_[0] <= 0.0 || result_.impact_times.empty()) return false;
      const double y_cm = cm_position(), v_cm = cm_velocity();
      if (v_cm <= 0.0) return false;
      // The integrator's energy wanders by about energy_drift: keep that much in hand.
      const double internal = std::max(0.0, energy() - 0.5 * mass_ * v_cm * v_cm) +
                              energy0_ * std::max(result_.energy_drift, 1e-12);
      const double reach = std::sqrt(2.0 * internal * compliance_ / chain_.masses[0]);
      return y_cm > reach;
    }
  }

  // The stated criterion where no proof exists (vocabulary.hpp, StopReason::quiet): receding,
  // off the wall, and no contact for max(2 n sqrt(m_max / k_min), the contact so far).
  bool quiet() const {
    if (result_.impact_times.empty() || u_[0] <= 0.0 || in_contact_) return false;
    const double first = result_.impact_times.front();
    const double last =
        opt_.wall == WallKind::hard ? result_.impact_times.back() : last_contact_end_;
    return cm_velocity() > 0.0 && time_ - last >= std::max(quiet_span_, last - first);
  }

  // The free chain's Y - x_1 = sum_i w_i r_i, w_i the mass beyond bond i over M; Cauchy-Schwarz
  // with V_i(r) >= kappa_i r^2 / 2 on the stretches E_int allows (bonds.hpp) gives
  // |Y - x_1| <= R = sqrt(2 E_int sum_i w_i^2 / kappa_i), which holds as long as x_1 > 0 (E_int
  // is then conserved). V > 0 and Y > R prove no further contact.
  bool bounded_bonds_receded() const {
    const double y_cm = cm_position(), v_cm = cm_velocity();
    if (v_cm <= 0.0) return false;
    const double internal = std::max(0.0, energy() - 0.5 * mass_ * v_cm * v_cm) +
                            energy0_ * std::max(result_.energy_drift, 1e-12);
    // First with the springs k_i (kappa_i <= k_i: if Y is within that reach, no proof).
    long double beyond = mass_, harmonic = 0, floor = 0;
    for (std::size_t i = 0; i + 1 < n_; ++i) {
      beyond -= chain_.masses[i];
      const long double w = beyond / mass_;
      harmonic += w * w / chain_.springs[i];
    }
    if (!(y_cm > std::sqrt(2.0 * internal * static_cast<double>(harmonic)))) return false;
    beyond = mass_;
    for (std::size_t i = 0; i + 1 < n_; ++i) {
      beyond -= chain_.masses[i];
      const long double w = beyond / mass_;
      const double kappa = bond_.stiffness_floor(i, internal);
      if (!(kappa > 0.0)) return false;  // a bond that could break
      floor += w * w / kappa;
    }
    return y_cm > std::sqrt(2.0 * internal * static_cast<double>(floor));
  }

  void finish() {
    const double v_cm = cm_velocity();
    result_.eta = v_cm * v_cm / (opt_.velocity * opt_.velocity);
    result_.velocity_ratio = v_cm / opt_.velocity;
    result_.collisions = result_.impact_times.size();
    result_.end_time = time_;
    if (!result_.impact_times.empty()) {
      const double last = opt_.wall == WallKind::hard ? result_.impact_times.back()
                                                      : (in_contact_ ? time_ : last_contact_end_);
      result_.contact_time = last - result_.impact_times.front();
    }
  }
};

// Any bond evaluator, on resolved options. The end-of-contact proof holds for linear (harmonic)
// bonds only; with Bond::linear false a run lasts `duration`.
template <class Bond>
MdResult run_md(const Chain& chain, const Bond& bond, const MdOptions& resolved_options,
                Observer* observer, const MdStart* start = nullptr) {
  Integration<Bond> integration(chain, bond, resolved_options, observer);
  if (start) integration.start_from(*start);
  return integration.run();
}

extern template MdResult run_md<HarmonicBond>(const Chain&, const HarmonicBond&, const MdOptions&,
                                              Observer*, const MdStart*);
extern template MdResult run_md<FpuAlphaBond>(const Chain&, const FpuAlphaBond&, const MdOptions&,
                                              Observer*, const MdStart*);
extern template MdResult run_md<FpuBetaBond>(const Chain&, const FpuBetaBond&, const MdOptions&,
                                             Observer*, const MdStart*);
extern template MdResult run_md<TodaBond>(const Chain&, const TodaBond&, const MdOptions&,
                                          Observer*, const MdStart*);
extern template MdResult run_md<LennardJonesBond>(const Chain&, const LennardJonesBond&,
                                                  const MdOptions&, Observer*, const MdStart*);
extern template MdResult run_md<HertzBond>(const Chain&, const HertzBond&, const MdOptions&,
                                           Observer*, const MdStart*);

}  // namespace restitution::engine
