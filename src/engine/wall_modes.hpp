#pragma once
// The modes of the chain with particle 1 on a wall spring zeta (K' = K + zeta e_1 e_1^T, paper
// Sec. V), as a rank-one update of the free modes. In the free (mass-weighted) basis
//
//   D' = diag(omega_k^2) + rho g g^T,   rho = zeta / m_1,   g_k = e_k[1],
//
// so the eigenvalues lambda_j = omega'_j^2 are the roots of the secular equation
// 1 + rho sum_k g_k^2 / (omega_k^2 - lambda) = 0 and the eigenvectors are
// u_j(k) = e'_j . e_k  proportional to  zhat_k / (omega_k^2 - lambda_j).
// LAPACK's dlaed4 (the divide-and-conquer kernel) returns the differences
// delta_jk = omega_k^2 - lambda_j to high relative accuracy even where they nearly vanish (tiny
// zeta); zhat comes from Loewner's formula (Gu & Eisenstat), which makes the computed vectors
// orthogonal to working precision. Nothing n x n is stored: a basis change recomputes the
// delta_jk from one stored offset per mode, O(n^2) time, O(n) memory.
// Modes with a negligible g_k do not feel the wall (deflated, as LAPACK's dlaed2 does).
#include <cstddef>
#include <vector>

#include "restitution/spectrum.hpp"

namespace restitution::engine {

class WallModes {
 public:
  WallModes(const Spectrum& free, double rho);  // rho = zeta / m_1 > 0

  const Spectrum& spectrum() const noexcept { return wall_; }  // omega'_j ascending, g'_j >= 0
  std::size_t size() const noexcept { return wall_.size(); }

  // e'_j . e_k, the basis change (O(n) each; j, k 0-based, k = 0 the free c.m. mode).
  double overlap(std::size_t j, std::size_t k) const;
  // alpha'_j = sum_k (e'_j . e_k) alpha_k for two vectors at once (positions and velocities).
  void to_wall(const std::vector<double>& a, const std::vector<double>& b,
               std::vector<double>& a_out, std::vector<double>& b_out) const;
  // alpha_k = sum_j (e'_j . e_k) alpha'_j, the inverse (the basis change is orthogonal).
  void to_free(const std::vector<double>& a, const std::vector<double>& b,
               std::vector<double>& a_out, std::vector<double>& b_out) const;

 private:
  Spectrum wall_;
  std::vector<double> d_;              // omega_k^2 of the free modes
  std::vector<std::size_t> active_;    // free modes that feel the wall
  std::vector<std::size_t> deflated_;  // free modes that do not (their wall mode is themselves)
  // Per wall mode j: is it the deflated free mode `source_[j]` or secular root `source_[j]`?
  std::vector<bool> secular_;
  std::vector<std::size_t> source_;
  // Secular roots r (over active_): origin index into active_, delta at the origin, 1 / norm.
  std::vector<std::size_t> origin_;
  std::vector<double> origin_delta_, inv_norm_;
  std::vector<double> zhat_;  // over active_

  double delta(std::size_t root, std::size_t a) const;  // omega_{active_[a]}^2 - lambda_root
};

}  // namespace restitution::engine
