#pragma once
// Molecular dynamics of the chain in particle coordinates, the paper's cross-check (Sec. II, last
// paragraph) and the route to forces normal modes cannot handle (anharmonic springs).
//
//   Euler-Cromer (symplectic Euler):  v <- v + dt a(x);  x <- x + dt v                  order 1
//   velocity Verlet:                  v <- v + dt/2 a;  x <- x + dt v;  v <- v + dt/2 a(x)  order 2
//   yoshida4: Verlet steps w dt, (1 - 2w) dt, w dt with w = 1 / (2 - 2^(1/3))            order 4
//             (Yoshida 1990, Forest & Ruth 1990; the middle step goes back in time)
//
// Walls (docs/conventions.md), acting on particle 1 only:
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
// The force law is a bond evaluator (engine/md_integration.hpp): an anharmonic spring is a new
// small struct with tension() and energy(), not a new integrator.
//
// The end is read off the state, as for the exact engine: when x_1 > 0 and the chain is free,
// x_1 >= Y + V t - R with R = sqrt(2 E_int C / m_1), E_int the internal energy and
// C = sum_{j>=2} g_j^2 / omega_j^2 the static compliance of particle 1 (O(n) from the spring
// tensions, no spectrum). V > 0 and Y > R proves no further contact. The well has no end of its
// own: it runs for `duration` (default: half the period of its lowest mode, paper Sec. V).
// Nonlinear bonds (engine/bonds.hpp): the same bound with each spring k_i replaced by a floor
// kappa_i <= 2 V_i(r) / r^2 over the stretches the internal energy allows, where those are
// bounded (fpu-alpha and lennard-jones only below their barrier); hertz beads are proved apart
// when every bond is open and the velocities increase along the chain. Without a proof a run
// stops at `duration` (horizon, not final).
//
// Timing, dt and the caps use the bonds' small-stretch stiffness; for hertz, which has none, the
// stiffness (3/2) k_H delta^(1/2) at the two-bead compression delta of speed v_c, so that the
// default step scales as the collision does (hertz eta is then independent of v_c to rounding).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "restitution/chain.hpp"
#include "restitution/observer.hpp"
#include "restitution/vocabulary.hpp"

namespace restitution {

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
  // The bond (conventions.md, "Beyond the paper"). Parameters given (> 0, or != 0 for alpha and
  // beta) replace the chain's springs; those not given follow from the chain's k_i, so that
  // every bond's small-stretch stiffness is k_i: toda a_i = k_i / b (or b_i = k_i / a),
  // lennard-jones eps_i = k_i a^2 / 72 (a the spacing), hertz k_H,i = k_i.
  BondKind bond = BondKind::harmonic;
  double alpha = 0.0;    // fpu-alpha (m/(t0^2 a))
  double beta = 0.0;     // fpu-beta (m/(t0^2 a^2))
  double toda_a = 0.0;   // toda force scale a (m a/t0^2)
  double toda_b = 0.0;   // toda inverse length b (1/a)
  double epsilon = 0.0;  // lennard-jones well depth (m a^2/t0^2)
  double hertz_k = 0.0;  // hertz k_H (m/(t0^2 a^(1/2)))
  // A thermal initial state (thermal.hpp) at `temperature` (m a^2/t0^2), drawn from `seed`: the
  // same draw as the exact solvers' (the modes of the chain, for nonlinear bonds those of their
  // small-stretch stiffness: the harmonic approximation of the canonical ensemble). Needs the
  // chain's eigenvectors: n <= max_normal_modes_size. Impact times count from the first contact.
  bool thermal = false;
  double temperature = 0.0;
  std::uint64_t seed = 1;
};

struct MdResult {
  std::size_t n = 0;          // number of particles
  double eta = 0;             // K_a / K_b from the c.m. velocity at the end (Eq. 1)
  double velocity_ratio = 0;  // V_end / v_c
  // hard: impacts (t = 0 included); soft, well: contact phases (x_1 < 0)
  std::size_t collisions = 0;
  double contact_time = 0;  // first contact to last impact / last contact end (t0)
  double energy_drift = 0;  // max over the run of |E(t)/E_0 - 1| (sampled every energy_every steps)
  std::size_t steps = 0;    // integration steps (a cut step at an impact counts as one)
  double end_time = 0;      // when the run stopped (t0)
  double dt = 0;            // the step used (t0)
  double duration = 0;      // the time limit used (t0)
  ImpactRule impact_rule = ImpactRule::automatic;  // the rule used (none for the well)
  // receded (proved over), duration (well), horizon (time limit: not final) or unstable
  StopReason stop_reason = StopReason::horizon;
  std::vector<double> impact_times;   // hard wall: t_p; soft: contact starts (t0)
  std::vector<double> impact_speeds;  // hard wall: v_p; soft: entry speeds (a/t0)
};

// C = sum_{j>=2} g_j^2 / omega_j^2 for the free chain, in O(n) (first_particle_response,
// chain.hpp).
double first_particle_compliance(const Chain& chain);
// The paper's step, 0.001 sqrt(m/k), with the lightest mass and stiffest spring (and wall).
double default_md_step(const Chain& chain, const MdOptions& options);
// About how many steps of `options.dt` the collision takes: twice a bound of the contact time
// (2 n sqrt(m_max / k_min), plus pi sqrt(M / zeta) for a soft wall).
double expected_md_steps(const Chain& chain, const MdOptions& options);

// Caps. md() refuses before it starts (InputError) a collision expected to need more than
// max_md_steps steps or max_md_particle_steps particle-steps (~3 h at 1 ns each), and a step at
// or beyond the stability limit 2 / omega_max (highest_frequency(), spectrum.hpp). A run stops
// with StopReason::horizon after max_md_steps steps or at `duration`, and with
// StopReason::unstable when its state becomes non-finite or its energy drifts by more than 100 %
// (a step near the stability limit).
inline constexpr std::size_t max_md_steps = 10'000'000'000;
inline constexpr double max_md_particle_steps = 1e13;

// Any bond of MdOptions::bond (harmonic: the chain's k_i). Throws InputError for a bad step, a
// zeta that does not fit the wall, a bad duration or bond parameter.
MdResult md(const Chain& chain, const MdOptions& options = {}, Observer* observer = nullptr);
// What md() refuses, without running: throws the same InputError.
void check_md_options(const Chain& chain, const MdOptions& options);

}  // namespace restitution
