#pragma once
// Perturbation theory of the soft (harmonic-well) collision, paper Sec. V, for any chain. With
// the free spectrum (omega_j, g_j), rho = zeta / m_1 and the c.m. mode j = 1 (g_1^2 = m_1 / M):
//
//   Eq. 17  (omega'_j)^2 = omega_j^2 + rho g_j^2          (first order; omega'_1^2 = zeta / M)
//   Eq. 19  C'_j / C'_1 = rho g_1 g_j / omega_j^2, j >= 2  (first-order eigenvectors, Eq. 18)
//   Eq. 20  1 - eta = sum_{j>=2} |C'_j|^2 / |C'_1|^2
//                   = zeta^2 / (m_1 M) sum_{j>=2} g_j^2 / omega_j^4
//                     (for equal masses the paper's zeta^2 / (m^2 n) sum ...)
//   Eq. 21  1 - eta ~ 2 zeta^2 n^2 / (3 pi^4 k^2)          (homogeneous, n -> infinity, as printed)
//
// Two notes, measured and explained in README.md (Reproducing the paper): Eq. 21 replaces the
// sum sum_q 1/q^4 = pi^4/90, dominated by its first terms, with the integral from q = 1, which
// is 1/3; so Eq. 20 / Eq. 21 -> pi^4 / 30 = 3.247. And Eq. 18 as printed lacks the vector e_k in
// the sum; it is read here as the standard first-order correction sum_k (...) e_k.
#include <cstddef>
#include <vector>

#include "restitution/chain.hpp"
#include "restitution/spectrum.hpp"

namespace restitution {

std::vector<double> first_order_frequencies(const Chain& chain, const Spectrum& free,
                                            double zeta);  // Eq. 17
// C'_j / C'_1 for j = 0..n-1 (index 0, the c.m. mode, is 1), Eq. 19.
std::vector<double> first_order_amplitudes(const Chain& chain, const Spectrum& free, double zeta);
double perturbative_inelasticity(const Chain& chain, const Spectrum& free,
                                 double zeta);  // Eq. 20 from the spectrum
// Eq. 20's sum from statics instead, sum_i m_i u_i^2 (chain.hpp): an independent O(n) evaluation.
double perturbative_inelasticity_static(const Chain& chain, double zeta);
double asymptotic_inelasticity(std::size_t n, double k, double zeta);  // Eq. 21 as printed

// Sec. V's predictions for one chain and zeta, side by side.
struct PerturbativeResult {
  double eta_perturbative = 0;              // 1 - Eq. 20
  double inelasticity_perturbative = 0;     // Eq. 20
  double eta_asymptotic = 0;                // 1 - Eq. 21 (homogeneous chains; NaN otherwise)
  double inelasticity_asymptotic = 0;       // Eq. 21 as printed (homogeneous chains; NaN otherwise)
  double lowest_frequency_first_order = 0;  // omega'_1 = sqrt(zeta / M), Eq. 17 (1/t0)
};
PerturbativeResult perturbation_theory(const Chain& chain, const Spectrum& free, double zeta);

}  // namespace restitution
