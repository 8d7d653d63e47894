#pragma once
// Molecular dynamics of the chain in particle coordinates, the paper's cross-check (Sec. II, last
// paragraph) and the route to forces normal modes cannot handle (anharmonic springs).
//
//   Euler-Cromer (symplectic Euler):  v <- v + dt a(x);  x <- x + dt v                  order 1
//   velocity Verlet:                  v <- v + dt/2 a;  x <- x + dt v;  v <- v + dt/2 a(x)  order 2
//
// Walls (conventions.md), acting on particle 1 only:
//   hard  x_1 = 0 reflects. `located`: the step is cut where the integrator's own position of
//         particle 1 (x_1 + s v_1 + s^2 a_1 for Euler-Cromer, x_1 + s v_1 + s^2 a_1 / 2 for
//         Verlet) reaches 0, and v_1 flips there: each integrator keeps its order, 1 and 2
//         (fitted in tests/test_md.cpp). `step_end` reflects x_1 and v_1 at the end of the step,
//         as the paper did: first order with an erratic constant for both integrators (at the
//         paper's dt it happens to be ~10x more accurate than located Euler-Cromer, whose
//         half-step-staggered v_1 biases every impulse the same way). Defaults: Euler-Cromer
//         step_end (the paper's method), velocity Verlet located.
//   soft  one-sided: force -zeta x_1 while x_1 < 0, nothing otherwise (the physical soft wall).
//         Its force has a kink at x_1 = 0; `located` cuts the steps there too, which keeps the
//         error smooth in dt (fitted order 2 for Verlet).
//   well  harmonic well H_I = zeta x_1^2 / 2 on both sides (paper Sec. V).
// The force law is a bond evaluator (HarmonicBond below): an anharmonic spring is a new small
// struct with tension() and energy(), not a new integrator.
//
// The end is read off the state, as for the exact engine: when x_1 > 0 and the chain is free,
// x_1 >= Y + V t - R with R = sqrt(2 E_int C / m_1), E_int the internal energy and
// C = sum_{j>=2} g_j^2 / omega_j^2 the static compliance of particle 1 (O(n) from the spring
// tensions, no spectrum). V > 0 and Y > R proves no further contact. The well has no end of its
// own: it runs for `duration` (default: half the period of its lowest mode, paper Sec. V).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <vector>

#include "restitution/chain.hpp"
#include "restitution/hard_wall.hpp"

namespace restitution {

enum class Integrator { euler_cromer, velocity_verlet };
enum class ImpactRule {
  automatic,  // step_end for Euler-Cromer (the paper's rule), located for velocity Verlet
  located,    // cut the step where the integrator's own x_1 reaches 0 (hard: reflect v_1 there;
              // one-sided soft: switch force law there)
  step_end,   // hard: reflect x_1 and v_1 at the end of the step in which x_1 < 0; soft: no cut
};
const char* to_string(ImpactRule rule) noexcept;
enum class WallKind { hard, soft, well };
const char* to_string(Integrator integrator) noexcept;
const char* to_string(WallKind wall) noexcept;

struct MdOptions {
  Integrator integrator = Integrator::velocity_verlet;
  double dt = 0.0;  // time step (t0); 0: 0.001 sqrt(m_min / k_max), the paper's choice
  WallKind wall = WallKind::hard;
  double zeta = 0.0;      // wall stiffness for soft and well (m/t0^2); must be 0 for hard
  double velocity = 1.0;  // v_c (a/t0)
  double duration = 0.0;  // well: run time (0: pi / omega'_1); others: give up after it
                          // (0: automatic, 100 (2 n sqrt(m_max/k_min) + 10))
  ImpactRule impact = ImpactRule::automatic;  // hard and soft walls: see ImpactRule
  std::size_t energy_every = 10;              // steps between energy samples for energy_drift
  std::size_t end_check_every = 64;           // steps between end-of-contact checks
};

enum class MdStop {
  receded,   // proved from the state: no further contact possible (hard, soft)
  duration,  // ran the requested time (well)
  horizon,   // gave up at `duration` without the proof (hard, soft): not final
};
const char* to_string(MdStop stop) noexcept;

struct MdResult {
  std::size_t n = 0;
  double eta = 0;             // K_a / K_b from the c.m. velocity at the end (Eq. 1)
  double velocity_ratio = 0;  // V_end / v_c
  std::size_t collisions =
      0;                    // hard: impacts (t = 0 included); soft, well: contact phases (x_1 < 0)
  double contact_time = 0;  // first contact to last impact / last contact end (t0)
  double energy_drift = 0;  // max over the run of |E(t)/E_0 - 1| (sampled every energy_every steps)
  std::size_t steps = 0;    // integration steps (a cut step at an impact counts as one)
  double end_time = 0;      // when the run stopped (t0)
  double dt = 0;            // the step used (t0)
  MdStop stop_reason = MdStop::horizon;
  std::vector<double> impact_times,
      impact_speeds;  // hard wall: t_p, v_p; soft: contact starts, entry speeds
};

// Bond evaluators: tension(i, stretch) = -dV_i/d(stretch), energy(i, stretch) = V_i.
struct HarmonicBond {
  static constexpr bool linear = true;
  const double* k;  // spring constants k_i
  double tension(std::size_t i, double stretch) const { return k[i] * stretch; }
  double energy(std::size_t i, double stretch) const { return 0.5 * k[i] * stretch * stretch; }
};

// What a run reports as it goes; the default ignores everything.
class MdObserver {
 public:
  virtual ~MdObserver() = default;
  virtual void on_impact(const ImpactEvent& /*event*/) {}
  // Positions x_i at time t, every `sample_every()` steps (0: never).
  virtual std::size_t sample_every() const { return 0; }
  virtual void on_sample(double /*t*/, const std::vector<double>& /*x*/) {}
};

// C = sum_{j>=2} g_j^2 / omega_j^2 for the free chain, in O(n) (first_particle_response,
// chain.hpp).
double first_particle_compliance(const Chain& chain);
// The paper's step, 0.001 sqrt(m/k), with the lightest mass and stiffest spring (and wall).
double default_md_step(const Chain& chain, const MdOptions& options);
// Throws InputError for a bad step, a zeta that does not fit the wall, or a bad duration.
MdOptions resolved(const Chain& chain, const MdOptions& options);

// Harmonic springs (the chain's k_i).
MdResult run_md(const Chain& chain, const MdOptions& options = {}, MdObserver* observer = nullptr);

// Any bond evaluator. The end-of-contact proof holds for linear (harmonic) bonds only; with
// Bond::linear false a run lasts `duration`.
template <class Bond>
MdResult run_md_with(const Chain& chain, const Bond& bond, const MdOptions& options,
                     MdObserver* observer = nullptr);

namespace detail {

template <class Bond>
class Integration {
 public:
  Integration(const Chain& chain, const Bond& bond, const MdOptions& opt, MdObserver* observer)
      : chain_(chain), bond_(bond), opt_(opt), observer_(observer), n_(chain.size()) {
    x_.resize(n_);
    v_.assign(n_, -opt.velocity);
    a_.assign(n_, 0.0);
    tension_.assign(n_ + 1, 0.0);  // tension_[i + 1] = bond i; tension_[0] = tension_[n] = 0
    inv_mass_.resize(n_);
    for (std::size_t i = 0; i < n_; ++i) {
      x_[i] = static_cast<double>(i) * chain.spacing;
      inv_mass_[i] = 1.0 / chain.masses[i];
    }
    mass_ = chain.total_mass();
    energy0_ = 0.5 * mass_ * opt.velocity * opt.velocity;
    if constexpr (Bond::linear) compliance_ = first_particle_compliance(chain);
    result_.n = n_;
    result_.dt = opt.dt;
  }

  MdResult run() {
    accelerations();
    track_contact();  // a soft wall's first contact starts at t = 0
    const double dt = opt_.dt;
    const std::size_t sample_every = observer_ ? observer_->sample_every() : 0;
    if (sample_every) observer_->on_sample(0.0, x_);
    while (true) {
      // The well runs to exactly `duration`: the last step is shortened to land on it.
      const double h = opt_.wall == WallKind::well ? std::min(dt, opt_.duration - time_) : dt;
      if (opt_.integrator == Integrator::velocity_verlet) {
        verlet_step(h);
      } else {
        euler_cromer_step(h);
      }
      ++result_.steps;
      track_contact();
      if (result_.steps % opt_.energy_every == 0) sample_energy();
      if (sample_every && result_.steps % sample_every == 0) observer_->on_sample(time_, x_);
      if (opt_.wall == WallKind::well) {
        if (time_ >= opt_.duration * (1.0 - 1e-15)) {
          result_.stop_reason = MdStop::duration;
          break;
        }
      } else if (result_.steps % opt_.end_check_every == 0 && no_further_contact()) {
        result_.stop_reason = MdStop::receded;
        break;
      } else if (time_ >= opt_.duration) {
        result_.stop_reason = MdStop::horizon;
        break;
      }
    }
    sample_energy();
    finish();
    return result_;
  }

 private:
  const Chain& chain_;
  const Bond& bond_;
  const MdOptions& opt_;
  MdObserver* observer_;
  std::size_t n_;
  std::vector<double> x_, v_, a_, tension_, inv_mass_;
  double mass_ = 0, energy0_ = 0, compliance_ = 0, time_ = 0;
  bool in_contact_ = false;
  double last_contact_end_ = 0;
  MdResult result_;

  double wall_force(double x1) const {
    if (opt_.wall == WallKind::well || (opt_.wall == WallKind::soft && x1 < 0.0))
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
    const double spacing = chain_.spacing;
    double* __restrict t = tension_.data();
    const double* __restrict x = x_.data();
    for (std::size_t i = 0; i + 1 < n_; ++i) t[i + 1] = bond_.tension(i, x[i + 1] - x[i] - spacing);
    double* __restrict a = a_.data();
    const double* __restrict im = inv_mass_.data();
    for (std::size_t i = 0; i < n_; ++i) a[i] = (t[i + 1] - t[i]) * im[i];
    a[0] += wall_force(x[0]) * im[0];
  }

  void drift_and_kick(double h) {  // v += h/2 a; x += h v
    double* __restrict x = x_.data();
    double* __restrict v = v_.data();
    const double* __restrict a = a_.data();
    const double half = 0.5 * h;
    for (std::size_t i = 0; i < n_; ++i) {
      v[i] += half * a[i];
      x[i] += h * v[i];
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
            dt, [&](double s) { return x_[0] + s * v_[0] + 0.5 * s * s * a1; },
            [&](double s) { verlet_substep(s); })) {
      return;
    }
    verlet_substep(dt);
    time_ += dt;
    reflect_at_step_end();
  }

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
    x_[0] = 0.0;  // on the wall (the polynomial root, to rounding)
    if (opt_.wall == WallKind::hard) reflect(time_);
    return true;
  }

  bool touching() const { return x_[0] < 0.0 || (x_[0] == 0.0 && v_[0] < 0.0); }

  void reflect_at_step_end() {
    if (opt_.wall == WallKind::hard && opt_.impact == ImpactRule::step_end && x_[0] < 0.0) {
      x_[0] = -x_[0];  // the paper's reflection at the end of the step
      reflect(time_);
    }
  }

  void euler_cromer_step(double dt) {
    // Euler-Cromer's own position of particle 1 after a step s is x_1 + s v_1 + s^2 a_1.
    const double a1 =
        (bond_.tension(0, x_[1] - x_[0] - chain_.spacing) + wall_force(x_[0])) / chain_.masses[0];
    if (cut_at_crossing(
            dt, [&](double s) { return x_[0] + s * v_[0] + s * s * a1; },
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
    // a from the current x; v += dt a; x += dt v (one fused loop after the tensions).
    const double spacing = chain_.spacing;
    double* __restrict t = tension_.data();
    double* __restrict x = x_.data();
    double* __restrict v = v_.data();
    const double* __restrict im = inv_mass_.data();
    for (std::size_t i = 0; i + 1 < n_; ++i) t[i + 1] = bond_.tension(i, x[i + 1] - x[i] - spacing);
    const double a0 = (t[1] - t[0] + wall_force(x[0])) * im[0];
    v[0] += dt * a0;
    x[0] += dt * v[0];
    for (std::size_t i = 1; i < n_; ++i) {
      v[i] += dt * (t[i + 1] - t[i]) * im[i];
      x[i] += dt * v[i];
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
    if (observer_) observer_->on_impact({result_.impact_times.size(), when, speed});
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
    for (std::size_t i = 0; i + 1 < n_; ++i)
      potential += bond_.energy(i, x_[i + 1] - x_[i] - chain_.spacing);
    return static_cast<double>(kinetic + potential + wall_energy(x_[0]));
  }

  void sample_energy() {
    result_.energy_drift = std::max(result_.energy_drift, std::abs(energy() / energy0_ - 1.0));
  }

  double cm_velocity() const {
    long double p = 0;
    for (std::size_t i = 0; i < n_; ++i) p += chain_.masses[i] * v_[i];
    return static_cast<double>(p / mass_);
  }

  // x_1 >= Y + V t - R for the free chain, R = sqrt(2 E_int C / m_1) (md.hpp).
  bool no_further_contact() const {
    if constexpr (!Bond::linear) {
      return false;
    } else {
      if (x_[0] <= 0.0 || result_.impact_times.empty()) return false;
      long double moment = 0;
      for (std::size_t i = 0; i < n_; ++i) {
        moment += chain_.masses[i] * (x_[i] - static_cast<double>(i) * chain_.spacing);
      }
      const double y_cm = static_cast<double>(moment / mass_), v_cm = cm_velocity();
      if (v_cm <= 0.0) return false;
      // The integrator's energy wanders by about energy_drift: keep that much in hand.
      const double internal = std::max(0.0, energy() - 0.5 * mass_ * v_cm * v_cm) +
                              energy0_ * std::max(result_.energy_drift, 1e-12);
      const double reach = std::sqrt(2.0 * internal * compliance_ / chain_.masses[0]);
      return y_cm > reach;
    }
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

}  // namespace detail

template <class Bond>
MdResult run_md_with(const Chain& chain, const Bond& bond, const MdOptions& options,
                     MdObserver* observer) {
  const MdOptions opt = resolved(chain, options);
  detail::Integration<Bond> integration(chain, bond, opt, observer);
  return integration.run();
}

extern template MdResult run_md_with<HarmonicBond>(const Chain&, const HarmonicBond&,
                                                   const MdOptions&, MdObserver*);

}  // namespace restitution
