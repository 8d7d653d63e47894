#pragma once
// A chain hitting a soft wall, solved exactly (docs/conventions.md; paper Sec. V).
//
// One-sided wall, the physical one: force -zeta x_1 on particle 1 while x_1 < 0, none while
// x_1 >= 0. The motion is piecewise harmonic: the free modes (omega_j, g_j) while x_1 > 0, the
// modes of K' = K + zeta e_1 e_1^T (wall_modes.hpp) while x_1 < 0. Positions and velocities are
// continuous at x_1 = 0, so a switch is the orthogonal change of basis alpha' = U alpha. Every
// switch is found by first_return.hpp (on y = x_1 in the free phase, y = -x_1 in contact), so no
// contact is missed, and the end is proved as for the hard wall (V > 0, Y > R).
//
// Harmonic well, the model of the paper's perturbation theory: H_I = zeta x_1^2 / 2 on both
// sides, one harmonic system. The initial state (every particle at -v_c, x_1 = 0) excites every
// mode of K' with B'_j = -v_c sqrt(M) c_j, c_j = e'_j . e_cm; the c.m. velocity is
// V(t) = -v_c sum_j c_j^2 cos(omega'_j t). The collision is half a period of the lowest mode
// (paper Sec. V), so eta = (V(pi / omega'_1) / v_c)^2.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "restitution/chain.hpp"
#include "restitution/observer.hpp"
#include "restitution/spectrum.hpp"
#include "restitution/vocabulary.hpp"

namespace restitution {

struct SoftWallOptions {
  double zeta = 0.0;            // wall stiffness zeta > 0 (m/t0^2)
  double velocity = 1.0;        // v_c (a/t0)
  std::size_t max_impacts = 0;  // stop after this many contact phases; 0: default_max_impacts
  std::size_t max_passes = 0;   // evaluations per switch search; 0: 10^6
  // A checkpoint file (empty: none), as for the hard wall: resume_soft_wall() continues from it.
  std::filesystem::path checkpoint;
  double checkpoint_every = 60.0;  // (s)
};

struct SoftWallResult {
  std::size_t n = 0;           // number of particles
  double eta = 0;              // K_a / K_b (Eq. 1)
  double velocity_ratio = 0;   // e = V_after / v_c
  double inelasticity = 0;     // 1 - eta as E_internal / E_0 at the end: full relative precision
  std::size_t collisions = 0;  // contact phases (x_1 < 0), the one from t = 0 included
  double contact_time = 0;     // first contact start (t = 0) to last contact end (t0)
  double energy_error = 0;     // |E_end - E_0| / E_0
  double cm_velocity = 0;      // V_after (a/t0)
  std::size_t passes = 0;  // O(n) passes over the modes; each switch adds an O(n^2) basis change
  std::size_t grazes = 0;  // touches within rounding of x_1 = 0 with no switch
  StopReason stop_reason = StopReason::receded;
  std::vector<double> impact_times;   // contact starts (t0); the first at t = 0
  std::vector<double> contact_ends;   // contact ends (t0)
  std::vector<double> impact_speeds;  // -xdot_1 at each contact start (a/t0)
};

// The usable wall stiffness: zeta in [1e-12 k_min, 1e12 k_max]. Beyond it the modes of K' cannot
// be told from the free ones (or from a clamped particle 1) in double precision and the results
// lose their meaning (the well's eta turned NaN below 1e-14 k and drifted at 1e30 k; the
// one-sided wall stopped at its search horizon). Throws InputError("zeta") outside.
void check_wall_stiffness(const Chain& chain, double zeta);

// The one-sided wall. Observers see on_start, on_impact at each contact start (the state then in
// contact: no free modes), and on_finish.
SoftWallResult soft_wall(const Chain& chain, const Spectrum& free, const SoftWallOptions& options,
                         Observer* observer = nullptr);
// Continues the run of a checkpoint file (SoftWallOptions::checkpoint), as resume_hard_wall().
// The one-sided wall from a thermal initial state (thermal.hpp), in the units given (no
// rescaling: every k, m, zeta, v_c within [2^-40, 2^40]). Impact times from the first contact.
SoftWallResult soft_wall_thermal(const Chain& chain, const Spectrum& free, double zeta,
                                 double velocity, double temperature, std::uint64_t seed,
                                 Observer* observer = nullptr);

SoftWallResult resume_soft_wall(const std::filesystem::path& file,
                                const std::filesystem::path& checkpoint = {},
                                double checkpoint_every = 0.0, Observer* observer = nullptr);

struct WellResult {
  std::size_t n = 0;          // number of particles
  double eta = 0;             // (V(t_half) / v_c)^2
  double velocity_ratio = 0;  // V(t_half) / v_c (positive: moving away)
  // 1 - eta = (1 - v)(1 + v), v = -V/v_c, each factor summed without cancellation
  double inelasticity = 0;
  double half_period = 0;       // t_half = pi / omega'_1, the collision's duration (t0)
  double lowest_frequency = 0;  // omega'_1, exact (1/t0)
  double cm_weight = 0;         // c_1^2: the share of E_0 in the lowest mode
  double energy_error = 0;      // 0: one harmonic system, solved in closed form
  StopReason stop_reason = StopReason::half_period;
};
// The harmonic well, exactly: eta after half a period of its lowest mode.
WellResult harmonic_well(const Chain& chain, const Spectrum& free, double zeta);

}  // namespace restitution
