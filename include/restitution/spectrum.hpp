#pragma once
// Normal modes of the free-free chain (paper Eqs. 4-6), mass weighted (docs/conventions.md):
//
//   D = M^{-1/2} K M^{-1/2} = L^T L,   L_{i,i} = -sqrt(k_i / m_i),  L_{i,i+1} = sqrt(k_i / m_{i+1})
//
// (L is (n-1) x n, one row per spring). The frequencies omega_j are the singular values of L,
// ascending, omega_1 = 0 the centre-of-mass mode. g_j = (g . e_j) is the first component of the
// normalised eigenvector e_j of D: all that the hard-wall mapping (Eqs. 11-13) needs.
//
// Closed form (homogeneous chain, m_i = m, k_i = k; docs/numerics.md):
//   omega_q = 2 sqrt(k/m) sin(pi q / 2n),  g_0 = 1/sqrt(n),  g_q = sqrt(2/n) cos(pi q / 2n).
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "restitution/chain.hpp"
#include "restitution/vocabulary.hpp"

namespace restitution {

struct Spectrum {
  std::vector<double> omega;  // omega_j (1/t0), ascending; omega[0] = 0 exactly (c.m. mode).
  std::vector<double> g;      // g_j >= 0, first components of the normalised eigenvectors of D.
  std::string solver;         // "closed-form" or "general".
  double completeness_error = 0.0;  // sum_j g_j^2 - 1 as computed, before renormalisation.
  // General solver only: how many g_j needed more than the double pole fit (sturm_laguerre.hpp):
  // a long-double sweep (the top of long chains), or LAPACK's twisted factorisation (modes
  // localised far from particle 1, with exponentially small g_j).
  std::size_t long_double_weights = 0, twisted_weights = 0;

  std::size_t size() const noexcept { return omega.size(); }
};

// Called now and then by the general solver's long loops, from one thread: the phase
// ("eigenvalues", then "tiny g_j" where some modes need the twisted factorisation), the work
// done and its total; returning false stops the solver, which then throws Interrupted
// (errors.hpp). Empty: no reports.
using SpectrumProgress =
    std::function<bool(const char* phase, std::size_t done, std::size_t total)>;

Spectrum closed_form_spectrum(const Chain& chain);
// Any chain, O(n) memory, O(n^2) time (src/sturm_laguerre.hpp): every lambda_j = omega_j^2 by
// Laguerre's method on the pivots of L^T L - x in factored form (each sweep gives the Sturm count,
// so no root is missed or found twice, and relatively accurate pivots, so the small omega_j keep
// their relative accuracy), 32 shifts per sweep in SIMD lanes, blocks of indices on OpenMP
// threads; g_j^2 from the pole of 1 / [(L^T L - x)^{-1}]_{11} at x = lambda_j.
Spectrum general_spectrum(const Chain& chain, const SpectrumProgress& progress = {});
// The same by LAPACK: dbdsqr on the bidiagonal L (dqds: high relative accuracy for every singular
// value) and dlar1v (the twisted factorisation of MRRR) for g_j. An independent cross-check.
Spectrum lapack_spectrum(const Chain& chain);
Spectrum spectrum(const Chain& chain, SpectrumSolver solver = SpectrumSolver::automatic,
                  const SpectrumProgress& progress = {});

// Throws InputError("spectrum", "does not belong to this chain: ...") unless `spectrum` is the
// free spectrum of `chain` (any solver), in O(n): the sizes, omega ascending from omega_1 = 0,
// g_j >= 0, and four identities of D = M^-1/2 K M^-1/2 (k_0 = k_n = 0, S_i = m_i + ... + m_n):
//
//   sum_j omega_j^2             = trace D   = sum_i (k_{i-1} + k_i) / m_i
//   sum_j g_j^2 omega_j^2       = D_11      = k_1 / m_1
//   sum_{j>=2} g_j^2 / omega_j^2 = (D^+)_11 = m_1 sum_i (S_{i+1} / M)^2 / k_i
//   g_1^2                       = m_1 / M
//
// Each side is a sum of positive terms, so rounding moves it by a few ulp of the terms' relative
// accuracy (1e-15 in omega_j; 1e-12 in the g_j that carry the sums), far below the tolerance,
// while another chain's spectrum of the same size misses at least one of them: the trace sees
// every spring and mass, the first moment the contact end, the compliance the whole mass
// distribution (a chain's mirror image has the same omega_j but not the same g_j).
void check_spectrum(const Chain& chain, const Spectrum& spectrum);

// The chain with particle 1 in a harmonic well H_I = zeta x_1^2 / 2 (paper Sec. V: K' is K with
// k_0 = zeta): D' = M^-1/2 K' M^-1/2 = L'^T L', L' the n x n lower bidiagonal with the wall
// spring as its first row. No zero mode; omega'_j ascending, g'_j = e'_j[1] >= 0. Same solvers
// (general, the default, or lapack; there is no closed form).
Spectrum wall_spectrum(const Chain& chain, double zeta,
                       SpectrumSolver solver = SpectrumSolver::general,
                       const SpectrumProgress& progress = {});

// omega_max, the highest normal-mode frequency of the chain (zeta = 0) or of K' with the wall
// spring zeta on particle 1 (zeta > 0), by bisection (LAPACK dstebz), O(n log(1/eps)) time:
// MD's stability limit is 2 / omega_max.
double highest_frequency(const Chain& chain, double zeta = 0.0);

// Full eigenvectors, O(n^2) memory: only for what needs every particle (trajectories, tests).
struct NormalModes {
  std::size_t n = 0;
  std::vector<double> omega;    // as in Spectrum, from LAPACK dstevd (absolute accuracy only)
  std::vector<double> vectors;  // column-major n x n: vectors[j * n + i] = e_j[i], e_j[0] >= 0

  double component(std::size_t i, std::size_t j) const noexcept { return vectors[j * n + i]; }
};
inline constexpr std::size_t max_normal_modes_size = 4000;  // 128 MB of eigenvectors
NormalModes normal_modes(const Chain& chain);               // throws InputError if n is larger

}  // namespace restitution
