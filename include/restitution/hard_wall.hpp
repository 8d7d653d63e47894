#pragma once
// A harmonic chain hitting a hard wall at x = 0, solved exactly by the normal-mode mapping of
// paper Eqs. 8-13:
//
//   C_j^(p) = C_j^(p-1) exp(-i omega_j dt_{p-1}) + 2 i v_p (g . e_j)                  (Eq. 11)
//   v_p = -xdot_1(t_p^-) = -Im[sum_j (g . e_j) C_j^(p-1) exp(-i omega_j dt_{p-1})]    (Eq. 12)
//   dt_{p-1}: the FIRST root of
//             y_1 = Re[sum_j (g . e_j) C_j^(p-1) e^{-i omega_j dt} / omega_j]           (Eq. 13)
//
// (mass weighted: factors sqrt(m_1)). The first root is found by a search that cannot step over
// a root; the run ends when a bound proves that no further impact is possible.
// eta = K_a / K_b = V_after^2 / v_c^2 (Eq. 1).
//
// hard_wall() is the entry point; it dispatches to an engine (HardWallOptions::engine). Today's
// engine is event-driven normal modes (O(n) per impact, O(n^2) per run, O(n) memory).
#include <cstddef>
#include <filesystem>
#include <vector>

#include "restitution/chain.hpp"
#include "restitution/observer.hpp"
#include "restitution/spectrum.hpp"
#include "restitution/vocabulary.hpp"

namespace restitution {

inline constexpr std::size_t automatic_extended_modes = static_cast<std::size_t>(-1);

// HardWallEngine::automatic picks the convolution engine from this n on (standard precision,
// fast search): the measured crossover of the two engines' times (docs/performance.md).
inline constexpr std::size_t convolution_crossover = 3000;

struct HardWallOptions {
  double velocity = 1.0;        // v_c > 0: initial speed of every particle towards the wall (a/t0)
  std::size_t max_impacts = 0;  // stop after this many impacts; 0: default_max_impacts(chain)
  std::size_t max_passes = 0;   // evaluations per return search; 0: automatic, 10^6
  Precision precision = Precision::standard;  // extended: the mapping in long double (~40x slower)
  // The reference search (~5 passes over the modes per impact) instead of the fast path (anchored
  // phases and Taylor models, ~1 per plateau impact); the same eta to ~1e-13 (docs/accuracy.md).
  bool reference = false;
  HardWallEngine engine = HardWallEngine::automatic;
  // The lowest internal modes carried in long double with the c.m.; automatic: none below
  // n = 256, then n / 128 (at least 8, at most 2048) in whole SIMD vectors (docs/numerics.md).
  std::size_t extended_modes = automatic_extended_modes;
  // A checkpoint file, rewritten atomically every `checkpoint_every` seconds of the run and when
  // it is interrupted (empty: none): resume_hard_wall() continues the run from it, bit for bit.
  std::filesystem::path checkpoint;
  double checkpoint_every = 60.0;  // (s)
};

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

// Continues the run a checkpoint file holds (HardWallOptions::checkpoint) to the end, bit for
// bit as if it had never stopped; its checkpoints then go to `checkpoint` (empty: the same file)
// every `checkpoint_every` seconds (0: as before). The observer sees the events after the resume
// only. Throws InputError("--resume") for a file that is not a whole checkpoint of this solver.
HardWallResult resume_hard_wall(const std::filesystem::path& file,
                                const std::filesystem::path& checkpoint = {},
                                double checkpoint_every = 0.0, Observer* observer = nullptr);

// The default cap on impacts: 100 (n + M / m_1) + 1000. Why it is generous: each impact raises
// the c.m. velocity by 2 m_1 v_p / M, and over a collision V rises by at most 2 v_c (from -v_c to
// at most +v_c), so sum_p v_p <= M v_c / m_1: more impacts than 100 (n + M / m_1) mean a mean
// impact speed below v_c / 100, far slower than any chain measured (a heavy-backed chain, masses
// [1, 1e6], takes 88371 impacts against a cap of 1.0e8). A run that reaches it stops with
// StopReason::max_impacts, not final.
std::size_t default_max_impacts(const Chain& chain);

// The paper's experiment (Sec. II): the chain unstrained, every particle moving at -v_c,
// particle 1 at the wall at t = 0. `spectrum` must be the chain's (spectrum.hpp) and outlive the
// call. Throws InputError for a bad chain, spectrum or option.
HardWallResult hard_wall(const Chain& chain, const Spectrum& spectrum,
                         const HardWallOptions& options = {}, Observer* observer = nullptr);

// The engine hard_wall() runs for these options (HardWallEngine::automatic resolved).
HardWallEngine chosen_engine(const Chain& chain, const HardWallOptions& options);

}  // namespace restitution
