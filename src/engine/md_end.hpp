#pragma once
// MD's end-of-contact proofs: once particle 1 is off a wall that lets go (md_walls.hpp) the
// chain is free, and each of these proves from the state alone that it never comes back. Which
// one applies is the bond's (bonds.hpp): `linear` bonds the compliance bound, `contact_only`
// beads the free-bead test, the others the bound with their stiffness floors. The integration
// (md_integration.hpp) checks first that x_1 > 0 after a contact, and hands in the c.m. and the
// internal energy it keeps in hand for its own drift.
#include <cmath>
#include <cstddef>
#include <span>

#include "restitution/chain.hpp"

namespace restitution::engine {

// C = sum_{j>=2} g_j^2 / omega_j^2 for the free chain, in O(n) (first_particle_response,
// chain.hpp).
inline double free_chain_compliance(const Chain& chain) {
  return std::sqrt(chain.masses[0]) * first_particle_response(chain)[0];
}

// Harmonic bonds: x_1 >= Y + V t - R for the free chain, R = sqrt(2 E_int C / m_1) (md.hpp).
// V > 0 (checked by the caller) and Y > R prove no further contact.
inline bool harmonic_chain_receded(double y_cm, double internal, double compliance, double m1) {
  const double reach = std::sqrt(2.0 * internal * compliance / m1);
  return y_cm > reach;
}

// Contact-only beads: every bond open and the velocities increasing along the chain keep every
// gap growing and particle 1 moving away, forever.
inline bool free_beads_apart(std::span<const double> u, std::span<const double> v) {
  if (v[0] <= 0.0) return false;
  for (std::size_t i = 0; i + 1 < u.size(); ++i) {
    if (u[i + 1] - u[i] < 0.0 || v[i + 1] < v[i]) return false;
  }
  return true;
}

// Bounded bonds: the free chain's Y - x_1 = sum_i w_i r_i, w_i the mass beyond bond i over M;
// Cauchy-Schwarz with V_i(r) >= kappa_i r^2 / 2 on the stretches E_int allows (bonds.hpp) gives
// |Y - x_1| <= R = sqrt(2 E_int sum_i w_i^2 / kappa_i), which holds as long as x_1 > 0 (E_int
// is then conserved). V > 0 (checked by the caller) and Y > R prove no further contact.
template <class Bond>
bool bounded_bonds_receded(const Bond& bond, const Chain& chain, double mass, double y_cm,
                           double internal) {
  const std::size_t n = chain.size();
  // First with the springs k_i (kappa_i <= k_i: if Y is within that reach, no proof).
  long double beyond = mass, harmonic = 0, floor = 0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    beyond -= chain.masses[i];
    const long double w = beyond / mass;
    harmonic += w * w / chain.springs[i];
  }
  if (!(y_cm > std::sqrt(2.0 * internal * static_cast<double>(harmonic)))) return false;
  beyond = mass;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    beyond -= chain.masses[i];
    const long double w = beyond / mass;
    const double kappa = bond.stiffness_floor(i, internal);
    if (!(kappa > 0.0)) return false;  // a bond that could break
    floor += w * w / kappa;
  }
  return y_cm > std::sqrt(2.0 * internal * static_cast<double>(floor));
}

}  // namespace restitution::engine
