#pragma once
// A one-dimensional harmonic chain (paper Eq. 3):
//
//   H_0 = sum_{i=1}^{n} m_i xdot_i^2 / 2 + sum_{i=1}^{n-1} k_i (x_{i+1} - x_i - a)^2 / 2
//
// Particle 1 is nearest the wall; spring i joins particles i and i+1. Units (docs/conventions.md):
// masses in m, lengths in a, times in t0 (= a / v_c for the default v_c = 1), springs in m / t0^2.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace restitution {

struct Chain {
  std::vector<double> masses;   // m_i > 0, i = 1..n, wall side first (m). Default 1 each.
  std::vector<double> springs;  // k_i > 0, i = 1..n-1, spring i joins i and i+1 (m / t0^2).
  double spacing = 1.0;         // a > 0, equilibrium spacing (a). Only positions depend on it.
  std::string name;             // how the chain was made, e.g. "homogeneous(n=9, k=8)".

  std::size_t size() const noexcept { return masses.size(); }  // n
  double total_mass() const noexcept;                          // M = sum m_i
  bool equal_masses() const noexcept;
  bool homogeneous() const noexcept;  // equal masses and equal springs: closed-form spectrum
};

// K = 1 / sum_i (1 / k_i), the stiffness of the whole chain as one spring (paper Sec. II).
double series_stiffness(const Chain& chain);

// Presets (docs/conventions.md). All throw InputError naming the offending argument.
Chain homogeneous(std::size_t n, double k = 1.0);  // k_i = k, m_i = 1
// Front floor((n-1)/2) springs (wall side) k_w, the rest k_s, ratio = k_w / k_s in (0, 1],
// normalised so that series_stiffness = 1 (paper Sec. IV: 1/k_w + 1/k_s = 2/(n-1), n odd).
Chain cushioned(std::size_t n, double ratio);
// Independent springs k_i = 1 + spread (2u - 1), u uniform in [0, 1), spread in [0, 1);
// masses likewise with mass_spread. The generator (mt19937_64, 53-bit u) is fixed, so a seed
// gives the same chain on every platform.
Chain random_chain(std::size_t n, std::uint64_t seed, double spread = 0.5,
                   double mass_spread = 0.0);

// Statics of particle 1 against the c.m. frame, without the spectrum (O(n)): the particle
// displacements u with x = M^{1/2} u = D^+ e_1 in mass-weighted coordinates. So
//   sqrt(m_1) u_1     = e_1 . D^+ e_1   = sum_{j>=2} g_j^2 / omega_j^2   (compliance; md.hpp)
//   sum_i m_i u_i^2   = |D^+ e_1|^2     = sum_{j>=2} g_j^2 / omega_j^4   (paper Eq. 20's sum)
std::vector<double> first_particle_response(const Chain& chain);

// Throws InputError unless n >= 2, springs.size() == n - 1, all m_i, k_i, a positive and finite.
void validate(const Chain& chain);

}  // namespace restitution
