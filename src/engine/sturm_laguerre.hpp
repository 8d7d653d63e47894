#pragma once
// Every eigenvalue of a symmetric tridiagonal T, given as a factored form (the relatively robust
// representation of LAPACK's MRRR), with each normalised eigenvector's component at one end
// index r, in O(n) memory and O(n^2) time spread over SIMD lanes and OpenMP threads. Used by
// spectrum.cpp (T = L^T L of the chain, r = particle 1).
//
// The form is given by the pivot recurrence of T - x I swept toward the index whose eigenvector
// component is wanted (particle 1):
//
//   p_0 = start - x;   for t = 0 .. m-1:  D_t = a_t + p_t,   p_{t+1} = p_t b_t / D_t - x;
//   gamma = end + p_m.
//
// The pivots {D_t, gamma} are those of a triangular factorisation of T - x (LAPACK's dlar1v:
// the stationary qd transform when sweeping forward, the progressive one backward), so
// count(x) = #{negative pivots} = #{eigenvalues < x} (Sylvester), and gamma(x) is the twisted
// pivot 1 / [(T - x)^{-1}]_{rr} at the end index r, whose residue at lambda_j is e_j[r]^2
// (sturm_laguerre.cpp: the pole fit, a long-double sweep, or the twisted factorisation).
#include <cstddef>
#include <functional>
#include <vector>

namespace restitution::engine {

struct PivotRecurrence {
  std::vector<double> a, b;  // m = a.size() = b.size() steps, all entries >= 0
  double start = 0.0, end = 0.0;
  std::size_t size() const noexcept { return a.size() + 1; }  // dimension of T
};

struct TridiagonalRoots {
  std::vector<double> lambda;     // ascending eigenvalues, index [first, n); entries below first: 0
  std::vector<double> component;  // |e_j[r]| at the same indices (normalised eigenvectors)
  std::vector<std::size_t> long_double;  // indices whose weight was recomputed in long double
  // Indices where the pole fit is not valid, modes with a tiny component at r: their weight
  // comes from the eigenvector (the twisted factorisation, as LAPACK's dlar1v).
  std::vector<std::size_t> twisted;
};

// Eigenvalues lambda_first .. lambda_{n-1} (0-based ascending order) and |e_j[r]|.
// Deterministic: the result does not depend on the number of OpenMP threads.
// `progress` (may be empty) is called from one thread with (phase, done, total); when it returns
// false the loops stop and Interrupted (errors.hpp) is thrown.
using RootsProgress = std::function<bool(const char*, std::size_t, std::size_t)>;
TridiagonalRoots tridiagonal_roots(const PivotRecurrence& form, std::size_t first,
                                   const RootsProgress& progress = {});

}  // namespace restitution::engine
