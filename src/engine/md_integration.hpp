#pragma once
// The MD integrators of md.hpp, templated on the bond evaluator (bonds.hpp) and the wall
// evaluator (md_walls.hpp): struct-of-arrays loops over particles (tensions, then
// accelerations), wall crossings located inside the step so that each integrator keeps its
// order, and the end read off the state (md_end.hpp).
//
// The state is the displacements u_i = x_i - i a, not the positions: a bond's stretch is then
// u_{i+1} - u_i, to relative rounding however small the motion is against the spacing (from
// positions, x_{i+1} - x_i - a keeps only the digits of the motion above eps n a, and MD's eta
// would depend on v and a), and the wall is at u_1 = x_1 = 0. Positions are formed only for
// observers.
//
// The loop's control is the one every engine shares (impact_loop.hpp): the observer's
// interrupt, and the stop reasons MD finds itself (an unstable state, the duration, the end's
// proof). MD writes no checkpoints and has no impact cap.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <type_traits>
#include <vector>

#include "engine/bonds.hpp"
#include "engine/impact_loop.hpp"
#include "engine/md_end.hpp"
#include "engine/md_options.hpp"
#include "engine/md_walls.hpp"
#include "restitution/chain.hpp"
#include "restitution/md.hpp"
#include "restitution/observer.hpp"

namespace restitution::engine {

// A start other than the paper's (a thermal state, thermal.hpp): displacements and velocities.
struct MdStart {
  std::vector<double> u, v;
};

template <class Bond, class Wall>
class Integration {
 public:
  Integration(const Chain& chain, const Bond& bond, const Wall& wall, const MdOptions& opt,
              Observer* observer)
      : chain_(chain),
        bond_(bond),
        wall_(wall),
        opt_(opt),
        observer_(observer),
        loop_(observer),
        n_(chain.size()),
        view_(*this) {
    u_.assign(n_, 0.0);
    v_.assign(n_, -opt.velocity);
    a_.assign(n_, 0.0);
    tension_.assign(n_ + 1, 0.0);  // tension_[i + 1] = bond i; tension_[0] = tension_[n] = 0
    inv_mass_.resize(n_);
    for (std::size_t i = 0; i < n_; ++i) inv_mass_[i] = 1.0 / chain.masses[i];
    mass_ = chain.total_mass();
    energy0_ = 0.5 * mass_ * opt.velocity * opt.velocity;
    if constexpr (Bond::linear) compliance_ = free_chain_compliance(chain);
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
    begin();
    while (true) {
      step(step_length());
      ++result_.steps;
      if (after_step()) break;
    }
    end();
    return result_;
  }

 private:
  const Chain& chain_;
  const Bond& bond_;
  const Wall wall_;
  const MdOptions& opt_;
  Observer* observer_;
  ImpactLoop loop_;  // the interrupt and why the run stopped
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

  std::vector<double> u_, v_, a_, tension_, inv_mass_;
  mutable std::vector<double> positions_;  // x_i = u_i + i a, for observers
  double mass_ = 0, energy0_ = 0, compliance_ = 0, time_ = 0, quiet_span_ = 0;
  bool in_contact_ = false;
  double last_contact_end_ = 0;
  std::size_t sample_every_ = 0;  // steps between observer samples (0: none)
  MdResult result_;

  // branch_: which branch of a kinked wall's force law a Yoshida step uses (-1: by x_1's sign).
  int branch_ = -1;

  // ---- the run: begin, a step, what follows it, the end ----

  void begin() {
    accelerations();
    track_contact();  // a penetrable wall's first contact starts at t = 0
    sample_every_ = steps_between_samples();
    if (observer_) observer_->on_start(view_);
    if (sample_every_) observer_->on_sample(view_);
  }

  std::size_t steps_between_samples() const {
    const double interval = observer_ ? observer_->sample_interval() : 0.0;
    if (!(interval > 0)) return 0;
    return static_cast<std::size_t>(std::max(1.0, std::round(interval / opt_.dt)));
  }

  // A wall that holds on runs to exactly `duration`: the last step is shortened to land on it.
  double step_length() const {
    if constexpr (!Wall::lets_go) return std::min(opt_.dt, opt_.duration - time_);
    return opt_.dt;
  }

  void step(double h) {
    if (opt_.integrator == Integrator::velocity_verlet) {
      verlet_step(h);
    } else if (opt_.integrator == Integrator::yoshida4) {
      yoshida_step(h);
    } else {
      euler_cromer_step(h);
    }
  }

  // The bookkeeping after a step, in order; true when the run stops there (loop_ says why).
  bool after_step() {
    // A step beyond the stability limit, or a bond that gives way, shows first in particle 1.
    if (!std::isfinite(u_[0]) || !std::isfinite(v_[0])) return loop_.stop(StopReason::unstable);
    track_contact();
    if (result_.steps % opt_.energy_every == 0 && !sample_energy())
      return loop_.stop(StopReason::unstable);
    // Asked every 512 steps: soon enough for a prompt stop, seldom enough to cost nothing.
    if (result_.steps % 512 == 0 && loop_.interrupted(view_)) return true;
    if (sample_every_ && result_.steps % sample_every_ == 0) observer_->on_sample(view_);
    return end_reached();
  }

  bool end_reached() {
    if constexpr (!Wall::lets_go) {
      if (time_ >= opt_.duration * (1.0 - 1e-15)) return loop_.stop(StopReason::duration);
    } else {
      const bool check = result_.steps % opt_.end_check_every == 0;
      if (check && no_further_contact()) return loop_.stop(StopReason::receded);
      if (!Bond::linear && check && quiet()) return loop_.stop(StopReason::quiet);
      if (time_ >= opt_.duration || result_.steps >= max_md_steps)
        return loop_.stop(StopReason::horizon);
    }
    return false;
  }

  // A state that is no longer finite at the end makes the run unstable, unless it was stopped
  // from outside: an interrupt says only where it stopped.
  void end() {
    if (!sample_energy() && loop_.reason() != StopReason::interrupted)
      loop_.stop(StopReason::unstable);
    result_.stop_reason = loop_.reason();
    finish();
    if (observer_) observer_->on_finish(view_);
  }

  // ---- forces and the integrators' loops ----

  // The wall's force on particle 1 (md_walls.hpp: rounded before the sums it enters).
  double wall_force(double x1) const { return rounded(wall_.force(x1, branch_)); }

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

  // ---- Euler-Cromer and velocity Verlet: a step, cut at a crossing of the wall ----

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

  // With located events at a kinked wall: if the integrator's own x_1(s) crosses 0 within this
  // step (into the wall, or out of a penetrable one), take the step only to the crossing, put x_1
  // on the wall and reflect (impenetrable) or just go on with the other force law. Keeps the
  // integrator's order.
  template <class Position, class Substep>
  bool cut_at_crossing(double dt, Position x1, Substep substep) {
    if constexpr (!Wall::kinked) {
      return false;
    } else {
      if (opt_.impact != ImpactRule::located) return false;
      const bool outside = !Wall::penetrable || !touching();
      const double end = x1(dt);
      if (outside ? end >= 0.0 : end < 0.0) return false;
      const double s = outside ? crossing(x1, dt) : crossing([&](double u) { return -x1(u); }, dt);
      if (s > 0.0) substep(s);
      time_ += s;
      u_[0] = 0.0;  // on the wall (the polynomial root, to rounding)
      if constexpr (!Wall::penetrable) reflect(time_);
      return true;
    }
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

  // The paper's reflection at the end of the step (ImpactRule::step_end, impenetrable walls).
  void reflect_at_step_end() {
    if constexpr (!Wall::penetrable) {
      if (opt_.impact == ImpactRule::step_end && u_[0] < 0.0) {
        u_[0] = -u_[0];
        reflect(time_);
      }
    }
  }

  // ---- Yoshida-4 ----

  // Yoshida's composition: Verlet steps w h, (1 - 2 w) h, w h; the middle one goes back in time,
  // so its stages leave the interval [t, t + h]. Each step therefore uses one branch of a kinked
  // wall's force law throughout (branch_, smooth on that side), and a crossing of x_1 = 0 within
  // the step is located on the composed map itself: s in (0, h] with x_1(Phi_s) = 0, by regula
  // falsi on trial steps from the saved state. The step is cut there, as in cut_at_crossing,
  // which keeps the order 4 (fitted in tests/test_md.cpp).
  static constexpr double yoshida_w = 1.3512071919596576;  // 1 / (2 - 2^(1/3))
  std::vector<double> saved_u_, saved_v_, saved_a_;

  void yoshida_substeps(double h) {
    verlet_substep(yoshida_w * h);
    verlet_substep((1.0 - 2.0 * yoshida_w) * h);
    verlet_substep(yoshida_w * h);
  }

  void yoshida_step(double dt) {
    if (!Wall::kinked || opt_.impact != ImpactRule::located) {
      yoshida_substeps(dt);
      time_ += dt;
      reflect_at_step_end();
      return;
    }
    const bool inside = Wall::penetrable && touching();
    if (branch_ != (inside ? 1 : 0)) {  // a new branch: its accelerations
      branch_ = inside ? 1 : 0;
      accelerations();
    }
    // A step moves x_1 by about dt |v_1| + dt^2 |a_1| / 2: only near the wall can it cross.
    const double reach = 8.0 * (dt * std::abs(v_[0]) + dt * dt * std::abs(a_[0])) + 1e-300;
    if (std::abs(u_[0]) > reach) {
      yoshida_substeps(dt);
      time_ += dt;
      return;
    }
    const std::optional<double> s = yoshida_crossing(dt, inside);
    if (!s) {
      time_ += dt;
      return;  // no crossing: the trial step is the step
    }
    time_ += *s;
    u_[0] = 0.0;  // on the wall (the root, to rounding)
    if constexpr (!Wall::penetrable) {
      reflect(time_);
    } else {
      branch_ = inside ? 0 : 1;  // the other branch from here
      accelerations();
    }
  }

  // Where the composed map from the state now first crosses x_1 = 0 within the step dt, with the
  // state advanced to it (the last trial on the near side); none, and the state advanced by the
  // whole step, when x_1 does not cross.
  std::optional<double> yoshida_crossing(double dt, bool inside) {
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
    if (f_hi >= 0.0 && !(inside && f_hi == 0.0)) return std::nullopt;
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
    return lo;
  }

  // ---- contacts ----

  bool touching() const { return u_[0] < 0.0 || (u_[0] == 0.0 && v_[0] < 0.0); }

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

  // A penetrable wall's contacts are the phases with x_1 inside (an impenetrable one's, its
  // reflections).
  void track_contact() {
    if constexpr (Wall::penetrable) {
      const bool now = touching();
      if (now && !in_contact_) record_contact(time_, -v_[0]);
      if (!now && in_contact_) last_contact_end_ = time_;
      in_contact_ = now;
    }
  }

  // When the last contact ended (before now): the last impact, or the last phase's end.
  double last_contact() const {
    if constexpr (Wall::penetrable) return last_contact_end_;
    return result_.impact_times.back();
  }

  // ---- energy, centre of mass ----

  double energy() const {
    long double kinetic = 0, potential = 0;
    for (std::size_t i = 0; i < n_; ++i) kinetic += 0.5L * chain_.masses[i] * v_[i] * v_[i];
    for (std::size_t i = 0; i + 1 < n_; ++i) potential += bond_.energy(i, u_[i + 1] - u_[i]);
    return static_cast<double>(kinetic + potential + wall_.energy(u_[0]));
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

  // ---- the end ----

  // The internal energy with the integrator's wander (about energy_drift) kept in hand.
  double internal_energy_in_hand(double v_cm) const {
    return std::max(0.0, energy() - 0.5 * mass_ * v_cm * v_cm) +
           energy0_ * std::max(result_.energy_drift, 1e-12);
  }

  // Off the wall after a contact, the bond's proof (md_end.hpp).
  bool no_further_contact() const {
    if (u_[0] <= 0.0 || result_.impact_times.empty()) return false;
    if constexpr (Bond::contact_only) {
      return free_beads_apart(u_, v_);
    } else {
      const double y_cm = cm_position(), v_cm = cm_velocity();
      if (v_cm <= 0.0) return false;
      const double internal = internal_energy_in_hand(v_cm);
      if constexpr (Bond::linear) {
        return harmonic_chain_receded(y_cm, internal, compliance_, chain_.masses[0]);
      } else {
        return bounded_bonds_receded(bond_, chain_, mass_, y_cm, internal);
      }
    }
  }

  // The stated criterion where no proof exists (vocabulary.hpp, StopReason::quiet): receding,
  // off the wall, and no contact for max(2 n sqrt(m_max / k_min), the contact so far).
  bool quiet() const {
    if (result_.impact_times.empty() || u_[0] <= 0.0 || in_contact_) return false;
    const double first = result_.impact_times.front();
    const double last = last_contact();
    return cm_velocity() > 0.0 && time_ - last >= std::max(quiet_span_, last - first);
  }

  void finish() {
    const double v_cm = cm_velocity();
    result_.eta = v_cm * v_cm / (opt_.velocity * opt_.velocity);
    result_.velocity_ratio = v_cm / opt_.velocity;
    result_.collisions = result_.impact_times.size();
    result_.end_time = time_;
    if (!result_.impact_times.empty()) {
      const double last = Wall::penetrable && in_contact_ ? time_ : last_contact();
      result_.contact_time = last - result_.impact_times.front();
    }
  }
};

// Any bond evaluator, against the wall of the resolved options. The end-of-contact proof holds
// where the bond has one (md_end.hpp); without it a run ends by the `quiet` criterion or lasts
// `duration`.
template <class Bond>
MdResult run_md(const Chain& chain, const Bond& bond, const MdOptions& resolved_options,
                Observer* observer, const MdStart* start = nullptr) {
  return with_wall(resolved_options, [&](const auto& wall) {
    Integration<Bond, std::decay_t<decltype(wall)>> integration(chain, bond, wall, resolved_options,
                                                                observer);
    if (start) integration.start_from(*start);
    return integration.run();
  });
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
