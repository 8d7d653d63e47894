// Eq. 16's leading-order theory (src/reproduce/asymptote_theory.hpp) against things that can
// disagree with it: tabulated Airy values, Airy's equation, exact integrals, the closed form of
// Eq. 16's sharp end, and the small-k expansion of B(k).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "reproduce/asymptote_theory.hpp"

using namespace restitution::reproduction;

TEST(AsymptoteTheory, AiryAgainstTabulatedValues) {
  // Abramowitz & Stegun Table 10.11 / DLMF 9.9 values.
  EXPECT_NEAR(airy_ai(0.0), 0.355028053887817239, 1e-16);
  EXPECT_NEAR(airy_ai_prime(0.0), -0.258819403792806798, 1e-16);
  EXPECT_NEAR(airy_ai(1.0), 0.135292416312881416, 1e-15);
  EXPECT_NEAR(airy_ai(-1.0), 0.535560883292352080, 1e-15);
  EXPECT_NEAR(airy_ai(2.0), 0.034924130423274379, 1e-15);
  EXPECT_NEAR(airy_ai(5.0), 1.083444281360744e-4, 1e-18);
  EXPECT_NEAR(airy_ai_prime(1.0), -0.159147441296793248, 1e-15);
  EXPECT_NEAR(airy_ai_prime(-1.0), -0.010160567116645209, 1e-15);
}

TEST(AsymptoteTheory, AirySatisfiesItsEquationAcrossTheSeriesBesselSeam) {
  // Ai'' = x Ai by central differences of Ai', on both sides of x = 2 where the method changes.
  for (double x : {-1.5, -0.4, 0.3, 1.2, 1.99, 2.01, 3.5, 7.0}) {
    const double h = 1e-5;
    const double second = (airy_ai_prime(x + h) - airy_ai_prime(x - h)) / (2 * h);
    EXPECT_NEAR(second, x * airy_ai(x), 1e-9 * (1 + std::abs(x))) << "x = " << x;
  }
  // Both methods are good to ~1e-12 relative at the seam (the header's accuracy).
  EXPECT_NEAR(airy_ai(2.0 - 1e-12), airy_ai(2.0 + 1e-12), 5e-12 * airy_ai(2.0));
  EXPECT_NEAR(airy_ai_prime(2.0 - 1e-12), airy_ai_prime(2.0 + 1e-12),
              5e-12 * std::abs(airy_ai_prime(2.0)));
}

TEST(AsymptoteTheory, AiryIntegrals) {
  EXPECT_NEAR(airy_tail(0.0), 1.0 / 3.0, 1e-15);  // int_0^inf Ai = 1/3
  // d/dx int_x^inf Ai = -Ai(x)
  for (double x : {-1.0, 0.5, 3.0}) {
    const double h = 1e-4;
    EXPECT_NEAR((airy_tail(x + h) - airy_tail(x - h)) / (2 * h), -airy_ai(x), 1e-9);
  }
}

TEST(AsymptoteTheory, TheSharpEndGivesEq16sClosedForm) {
  // Eq. 16: (4 / pi) int_0^inf sin^2(u^3/3) / u^2 du, the integral in closed form
  // 3^(-4/3) (-Gamma(-1/3)) cos(pi / 6) 2^(-2/3).
  const double mu = 1.0 / 3.0, pi = std::numbers::pi;
  const double closed = 4 / pi * std::pow(3.0, -4.0 / 3.0) *
                        (-std::tgamma(-mu) * std::cos(pi * mu / 2) * std::pow(2.0, mu - 1));
  const AsymptoteTheory t = asymptote_theory();
  EXPECT_NEAR(closed, 0.652184, 5e-7);
  EXPECT_NEAR(t.A_sharp, closed, 1e-8) << "quadrature error estimate " << t.A_sharp_error;
  EXPECT_LT(t.A_sharp_error, 1e-7);
  EXPECT_LT(std::abs(t.A_sharp - closed), 10 * t.A_sharp_error + 1e-12);
}

TEST(AsymptoteTheory, EndPhaseConstantsAreConsistent) {
  const AsymptoteTheory t = asymptote_theory();
  EXPECT_NEAR(airy_tail(t.x0), 0.5, 1e-14);
  EXPECT_NEAR(t.tau0, -t.x0 / std::cbrt(4.0), 1e-15);
  EXPECT_NEAR(end_profile(t.tau0 - 1e-9), 0.0, 1e-8);
  EXPECT_EQ(end_profile(t.tau0 + 1e-6), 0.0);
  EXPECT_NEAR(end_profile(-6.0), 1.0, 1e-9);  // the plateau's density far before the echo
  EXPECT_NEAR(end_profile(0.0), 1.0 / 3.0, 1e-14);
  // B(0) = 0 (the impulses' total is the plateau's), and B(k) = -2 i k Ai'(x0) + O(k^2).
  const double k = 1e-4;
  const std::complex<double> b = end_factor(k);
  EXPECT_NEAR(std::abs(end_factor(0.0)), 0.0, 1e-14);
  EXPECT_NEAR(b.imag() / k, -2 * airy_ai_prime(t.x0), 1e-6);
  EXPECT_NEAR(t.low_mode, std::norm(b) / std::pow(std::cbrt(4.0) * k, 2), 1e-6);
  // The end phase lowers the constant below the sharp end's; its quadrature is as tight.
  EXPECT_LT(t.A_inf, t.A_sharp - 0.05);
  EXPECT_LT(t.A_inf_error, 1e-7);
  EXPECT_GT(t.omega90, t.omega50);
}
