#pragma once
// A harmonic chain hitting a hard wall at x = 0, solved exactly by the normal-mode mapping of
// paper Eqs. 8-13:
//
//   C_j^(p) = C_j^(p-1) exp(-i omega_j dt_{p-1}) + 2 i v_p (g . e_j)             (Eq. 11)
//   v_p = -xdot_1(t_p^-) = -Im[sum_j (g . e_j) C_j^(p-1) exp(-i omega_j dt_{p-1})]  (Eq. 12)
//   dt_{p-1}: the FIRST root of y_1 = Re[sum_j (g . e_j) C_j^(p-1) e^{-i omega_j dt} / omega_j]
//   (Eq. 13)
//
// (mass weighted: factors sqrt(m_1) as in modal_state.hpp). The first root is found by
// first_return.hpp, which cannot step over a root; the run ends when a bound proves that no
// further impact is possible. eta = K_a / K_b = V_after^2 / v_c^2 (Eq. 1).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "restitution/chain.hpp"
#include "restitution/first_return.hpp"
#include "restitution/modal_state.hpp"
#include "restitution/spectrum.hpp"

namespace restitution {

struct HardWallOptions {
  double velocity = 1.0;        // v_c > 0: initial speed of every particle towards the wall (a/t0).
  std::size_t max_impacts = 0;  // stop after this many impacts; 0: automatic, 100 n + 1000.
  std::size_t max_passes = 0;   // per return search; 0: automatic, 10^6 evaluations.
  // The lowest internal modes carried in long double with the c.m. (modal_state.hpp).
  std::size_t extended_modes = ModalState<double>::automatic_extended_modes;
  // Anchored phases and Taylor models: one pass per plateau impact (modal_state.hpp); false: the
  // reference search, ~5 passes per impact. Both give the same eta to ~1e-13 for n = 10^3..10^5
  // (README, Accuracy).
  bool fast_path = true;
};

enum class StopReason {
  receded,      // proved: the chain recedes and no further impact is possible
  max_impacts,  // hit HardWallOptions::max_impacts; eta is not final
  horizon,      // a return search hit max_passes without a proof either way; eta is not final
};
const char* to_string(StopReason reason) noexcept;

struct HardWallResult {
  std::size_t n = 0;            // number of particles
  double eta = 0;               // K_a / K_b: c.m. kinetic energy after / before (Eq. 1)
  double velocity_ratio = 0;    // e = V_after / v_c = sqrt(eta), the engineering coefficient
  double inelasticity = 0;      // 1 - eta as E_internal / E_0 at the end: full relative precision
  std::size_t collisions = 0;   // f: impacts of particle 1, the one at t = 0 included
  double contact_time = 0;      // T = t_f - t_1 (t0)
  double energy_error = 0;      // |E_end - E_0| / E_0, E the total energy
  double cm_velocity = 0;       // V_after (a/t0)
  double impulse = 0;           // sum_p 2 m_1 v_p, total impulse from the wall (m a/t0)
  double plateau_interval = 0;  // median of dt_p, p = 1..f-1 (t0); 0 if f < 2
  double plateau_speed = 0;     // median of v_p, p = 1..f (a/t0)
  double lambda = 0;  // plateau_interval / sqrt(m_1 / k_1) (paper's lambda for homogeneous chains)
  double kappa = 0;   // plateau_speed / v_c (paper's kappa)
  std::size_t grazes = 0;       // touches within rounding of the wall with no impulse
  std::size_t passes = 0;       // passes over all modes (search evaluations + one per impact)
  std::size_t evaluations = 0;  // search jets, passes and Taylor-model evaluations alike
  StopReason stop_reason = StopReason::receded;
  std::vector<double> impact_times;   // t_p, p = 1..f (t0); t_1 = 0
  std::vector<double> impact_speeds;  // v_p = -xdot_1(t_p^-), p = 1..f (a/t0); v_1 = v_c
};

// Observers: any object with these members; deriving from NullObserver makes each optional.
// They see the state right after each impact; a NullObserver costs nothing.
struct ImpactEvent {
  std::size_t p;  // impact number, 1-based
  double time;    // t_p (t0)
  double speed;   // v_p (a/t0)
};

struct NullObserver {
  template <class State>
  void on_start(const State&) {}  // before the first impact (p = 0)
  template <class State>
  void on_impact(const ImpactEvent&, const State&) {}
  // The free flight that starts at t_begin (just after an impact) with `state` and lasts until
  // t_end (the next impact; +infinity after the last one).
  template <class State>
  void on_flight(const State&, double /*t_begin*/, double /*t_end*/) {}
  template <class State>
  void on_finish(const State&, const HardWallResult&) {}
};

namespace detail {
HardWallOptions resolved(const HardWallOptions& options, std::size_t n);
void check_inputs(const Chain& chain, const Spectrum& spectrum, const HardWallOptions& options);
void finish(HardWallResult& result, const Chain& chain, double velocity, double energy_start,
            double energy_end, double internal_energy, double cm_velocity);
}  // namespace detail

template <class Real = double, class Observer = NullObserver>
HardWallResult run_hard_wall(const Chain& chain, const Spectrum& spectrum,
                             const HardWallOptions& options = {},
                             Observer&& observer = Observer{}) {
  detail::check_inputs(chain, spectrum, options);
  const HardWallOptions opt = detail::resolved(options, chain.size());
  ModalState<Real> state(chain, spectrum, opt.velocity, opt.extended_modes, opt.fast_path);
  const double energy_start = state.total_energy();
  HardWallResult result;
  // Room for a typical run (f ~ 0.87 n impacts on a homogeneous chain): growing by doubling
  // would touch twice the pages, and a fresh page costs ~10 us on the test machine's VM. Pages
  // reserved but never written are never touched.
  const std::size_t expected = std::min<std::size_t>(opt.max_impacts, chain.size() + 64);
  result.impact_times.reserve(expected);
  result.impact_speeds.reserve(expected);
  observer.on_start(state);

  long double time = 0;  // t_p, accumulated in extended precision (only records use it)
  Real tau = 0, speed = static_cast<Real>(opt.velocity);
  const Real two_m1 = 2 * static_cast<Real>(chain.masses.front());
  Real impulse = 0;
  while (true) {
    const Flight<Real> flight = state.impact(tau, speed);
    time += tau;
    impulse += two_m1 * speed;
    result.impact_times.push_back(static_cast<double>(time));
    result.impact_speeds.push_back(static_cast<double>(speed));
    const ImpactEvent event{result.impact_times.size(), static_cast<double>(time),
                            static_cast<double>(speed)};
    observer.on_impact(event, state);

    const Return<Real> next =
        first_return<Real>([&](Real t, bool accurate) { return state.jet(t, accurate); },
                           flight.start, flight.bounds, opt.max_passes);
    result.grazes += next.grazes;
    result.evaluations += next.passes;
    const bool hit = next.outcome == ReturnOutcome::impact;
    observer.on_flight(
        state, event.time,
        hit ? static_cast<double>(time + next.tau) : std::numeric_limits<double>::infinity());
    if (!hit) {
      result.stop_reason =
          next.outcome == ReturnOutcome::receded ? StopReason::receded : StopReason::horizon;
      break;
    }
    if (result.impact_times.size() >= opt.max_impacts) {
      result.stop_reason = StopReason::max_impacts;
      break;
    }
    tau = next.tau;
    speed = next.speed;
  }
  result.impulse = static_cast<double>(impulse);
  result.passes = state.passes();
  detail::finish(result, chain, opt.velocity, energy_start, state.total_energy(),
                 state.internal_energy(), state.cm_velocity());
  observer.on_finish(state, result);
  return result;
}

}  // namespace restitution
