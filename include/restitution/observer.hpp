#pragma once
// One observer for every solver (hard wall, soft wall, MD): callbacks at the events of a run,
// each shown the chain's state at that moment. Derive from Observer and override what you need;
// a run without an observer (nullptr) pays one branch per event, nothing else.
//
//   on_start    before the first impact (p = 0)
//   on_impact   right after each impact (hard wall; MD hard wall), or at each contact start
//               (soft walls)
//   on_flight   normal-mode solvers (hard wall): the free flight [t_begin, t_end) that the state
//               describes exactly, t_end = +infinity after the last impact
//   on_sample   particle solvers (MD): every sample_interval() of time
//   on_finish   after the end (proved, or the stop reason says why not)
//   keep_going  polled between events; false stops the run (StopReason::interrupted)
//
// The state of a normal-mode solver is its modes at the reference time (paper Eqs. 5-7):
//   y(t) = Y + V (t - t_ref) + M^{-1/2} sum_{j>=2} e_j Re[C_j e^{-i omega_j (t - t_ref)}] / omega_j
// with C_j mass weighted, so E_j = |C_j|^2 / 2. The state of MD is its particles.
#include <complex>
#include <cstddef>
#include <span>

#include "restitution/vocabulary.hpp"

namespace restitution {

class State {
 public:
  virtual ~State() = default;
  virtual double time() const noexcept = 0;             // t_ref, the time this state is at (t0)
  virtual std::size_t size() const noexcept = 0;        // n, particles
  virtual double cm_position() const noexcept = 0;      // Y, c.m. displacement at t_ref (a)
  virtual double cm_velocity() const noexcept = 0;      // V (a/t0)
  virtual double internal_energy() const noexcept = 0;  // sum_{j>=2} E_j (m a^2/t0^2)

  // Normal-mode solvers. Modes 0-based, j = 0 the c.m. mode (omega = 0, C = 0, E_0 = M V^2 / 2).
  // Empty for MD, and for a soft wall while in contact (its modes are then those of K').
  virtual std::span<const double> omega() const noexcept { return {}; }  // omega_j (1/t0)
  virtual std::complex<double> amplitude(std::size_t /*j*/) const noexcept { return {}; }  // C_j
  virtual double mode_energy(std::size_t /*j*/) const noexcept { return 0; }  // E_j (m a^2/t0^2)

  // Particle solvers (MD): x_i (a) and xdot_i (a/t0) at t_ref, i = 0..n-1 (0: particle 1).
  virtual std::span<const double> positions() const noexcept { return {}; }
  virtual std::span<const double> velocities() const noexcept { return {}; }
};

class Observer {
 public:
  virtual ~Observer() = default;
  virtual void on_start(const State& /*state*/) {}
  virtual void on_impact(const ImpactEvent& /*event*/, const State& /*state*/) {}
  virtual void on_flight(const State& /*state*/, double /*t_begin*/, double /*t_end*/) {}
  // Particle solvers call on_sample every max(1, round(sample_interval() / dt)) steps, and once
  // at t = 0; 0 (the default): never.
  virtual double sample_interval() const { return 0; }
  virtual void on_sample(const State& /*state*/) {}
  virtual void on_finish(const State& /*state*/) {}
  // Asked between events (after each impact or switch; every 512 MD steps), shown the state
  // then: false stops the run with StopReason::interrupted and its result so far (how the CLI's
  // signals and Python's Ctrl-C stop a long call; progress lines read the state here too).
  virtual bool keep_going(const State& /*state*/) { return true; }
};

}  // namespace restitution
