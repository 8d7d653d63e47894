#pragma once
// Eq. 16's limit at leading order: the end phase of the impact sequence (docs/numerics.md,
// "Eq. 16's limit"). Homogeneous chain, hard wall, m = k = a = v_c = 1.
//
// Near the echo of the far end, t = 2n + n^(1/3) tau, the impulse density of the wall is
//   Phi(tau) = 1 - 2 S(a tau),  S(x) = int_{-x}^inf Ai(u) du,  a = 4^(1/3),
// until it reaches zero at tau_0 = -x_0 / a, int_{x_0}^inf Ai = 1/2. After the last impact
//   E_q = (1/n) |B(k_q)|^2 / omega_q^2,  k_q = pi q / (a n^(2/3)),
//   B(k) = 1 - 2 e^{-i k^3/3} int_{x_0}^inf Ai(x) e^{-i k x} dx,
// so 1 - eta -> A_inf n^(-2/3) with A_inf = (2 / (pi a)) int_0^inf |B(k)|^2 / k^2 dk. The paper's
// sharp end (Eq. 14: the force stops at t = 2n) is B_14(k) = 1 - e^{-i k^3/3}, whose integral is
// Eq. 16's (4 / pi) int_0^inf sin^2(u^3/3) / u^2 du = 0.652184.
//
// Further predictions, with omega_q = pi q / n = a k_q n^(-1/3) at these q: E_q n^(1/3) =
// |B(k)|^2 / (a k)^2 -> 4 Ai'(x_0)^2 / a^2 for the lowest modes (k -> 0: B(k) = -2 i k Ai'(x_0)
// + O(k^2), since int_{x_0}^inf x Ai = -Ai'(x_0)); the lost energy's median frequency
// omega_50 = a k_50 n^(-1/3), k_50 halving the integral.
#include <complex>

namespace restitution::reproduction {

// Ai(x) and Ai'(x) for x >= -2 (the range the theory needs): Maclaurin series (Ai'' = x Ai)
// up to x = 2, where its terms stay below e^((2/3) 2^(3/2)) ~ 7 times the sum; above, the modified
// Bessel form Ai = sqrt(x/3) K_{1/3}(zeta) / pi, Ai' = -x K_{2/3}(zeta) / (pi sqrt 3),
// zeta = (2/3) x^(3/2) (libstdc++'s std::cyl_bessel_k), which has no cancellation there. Both
// are good to ~1e-12 relative near the seam (tests: tabulated values, Ai'' = x Ai), far more
// than the theory's four digits need.
double airy_ai(double x);
double airy_ai_prime(double x);
// int_x^inf Ai(u) du for x >= -2, by Gauss-Legendre panels to u = 14 (Ai(14) < 1e-17).
double airy_tail(double x);

// The end-phase impulse density Phi(tau) (0 from tau_0 on).
double end_profile(double tau);
// B(k) of the end phase.
std::complex<double> end_factor(double k);

struct AsymptoteTheory {
  double a = 0;              // 4^(1/3)
  double x0 = 0;             // int_{x0}^inf Ai = 1/2
  double tau0 = 0;           // -x0 / a: where Phi reaches zero (units of n^(1/3))
  double A_inf = 0;          // (2 / (pi a)) int_0^inf |B|^2 / k^2 dk
  double A_inf_error = 0;    // quadrature error estimate (resolution and cut-off changes)
  double A_sharp = 0;        // the same quadrature with B_14: Eq. 16's constant
  double A_sharp_error = 0;  //
  double low_mode = 0;       // lim E_q n^(1/3) of the lowest modes: 4 Ai'(x0)^2 / a^2
  double omega50 = 0;        // omega_50 n^(1/3): half the lost energy lies below (sqrt(k/m))
  double omega90 = 0;        // the same for 90%
};

// Every number of the leading-order theory, by quadrature (~0.5 s).
AsymptoteTheory asymptote_theory();

}  // namespace restitution::reproduction
