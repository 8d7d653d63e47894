#pragma once
// Two chains colliding (conventions.md, "Beyond the paper"): chain A on the left moving at +v_A,
// chain B on the right moving at -v_B, each unstrained, A's last mass touching B's first at
// t = 0. Each contact is the elastic collision of those two masses (impulse J = 2 mu w on B, -J
// on A, mu = m_a m_b / (m_a + m_b), w the closing speed). Between contacts each chain evolves
// exactly in its own normal modes (Eqs. 5-6), so the gap
//
//   s(t) = x_B,1 - x_A,n = (Y_B - Y_A) + (V_B - V_A) t + sum_B h_j Re[C_j e^{-i w_j t}] / w_j
//                                                    - sum_A h_j Re[C_j e^{-i w_j t}] / w_j
//
// (h_j = g_j / sqrt(m_c), g_j the contact particle's component of mode j) is one mode sum over
// both spectra. The next contact is its first root, found by steps that cannot pass one (a
// lower bound of s by its third-order jet); the run ends when both chains' bounds prove the gap
// can never close: V_B - V_A > 0 and Y_B - Y_A > R_A + R_B, R = sqrt(2 E_int C / m_c).
//
// e = (V_B' - V_A') / (V_A - V_B) from the c.m. velocities after the last contact; eta = e^2
// is the ratio of the relative c.m. kinetic energy mu_AB (V_A - V_B)^2 / 2 after to before.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "restitution/chain.hpp"
#include "restitution/observer.hpp"
#include "restitution/spectrum.hpp"
#include "restitution/vocabulary.hpp"

namespace restitution {

struct CollideOptions {
  double velocity = 1.0;        // v_A (a/t0): A moves right
  double other_velocity = 0.0;  // v_B (a/t0): B moves left; v_A + v_B > 0
  std::size_t max_impacts = 0;  // 0: 100 (n_A + n_B + M_A / m_a + M_B / m_b) + 1000
  // Thermal chains (thermal.hpp): T in m a^2/t0^2 (k_B = 1; m v_c^2 at v_c = 1); 0: cold.
  // A draws from `seed`, B from a second stream of it; the gap starts at D_A + D_B + U, U one
  // period of the lower of the two lowest modes at the closing speed, t = 0 the first contact.
  double temperature = 0.0;
  std::uint64_t seed = 1;
};

struct CollideResult {
  std::size_t n = 0, other_n = 0;         // particles of A and of B
  double restitution_coefficient = 0;     // e = (V_B' - V_A') / (V_A - V_B)
  double eta = 0;                         // e^2: relative c.m. kinetic energy after / before
  std::size_t collisions = 0;             // contacts, the one at t = 0 included
  double contact_time = 0;                // last contact - first (t0)
  double energy_error = 0;                // |E_end - E_0| / E_0, E the total energy
  double momentum_error = 0;              // |P_end - P_0| / (M_A v_A + M_B v_B)
  double velocity_a = 0, velocity_b = 0;  // V_A', V_B' after the last contact (a/t0)
  double internal_energy_a = 0, internal_energy_b = 0;  // at the end (m a^2/t0^2)
  std::size_t grazes = 0;                               // touches within rounding with no impulse
  std::size_t evaluations = 0;                          // passes over both chains' modes
  StopReason stop_reason = StopReason::receded;
  std::vector<double> impact_times;     // t_p (t0), t_1 = 0
  std::vector<double> impact_speeds;    // w_p, closing speed of the two contact masses (a/t0)
  std::vector<double> impact_impulses;  // J_p on B (m a/t0)
  // E_j of each chain at the end, j = 0 its c.m. (M V^2 / 2), then its internal modes, with the
  // frequencies (1/t0).
  std::vector<double> mode_energies_a, mode_energies_b, omega_a, omega_b;
};

// Throws InputError for a bad chain or option. The spectra are computed (SpectrumSolver).
CollideResult collide(const Chain& a, const Chain& b, const CollideOptions& options = {},
                      SpectrumSolver solver = SpectrumSolver::automatic,
                      Observer* observer = nullptr);

// A's last mass first: the chain as seen from its other end.
Chain reversed(const Chain& chain);

}  // namespace restitution
