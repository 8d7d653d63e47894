// The root search on synthetic signals y(tau) = c + v tau + sum_k a_k cos(w_k tau + phi_k), where
// the true answer is known: first root, several close roots, grazing on both sides of the band.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "engine/first_return.hpp"
#include "support.hpp"

using namespace restitution;
using namespace restitution::engine;
using restitution::testing::near_absolute;
using restitution::testing::near_relative;

namespace {

struct Signal {
  double c = 0, v = 0;
  std::vector<double> a, w, phi;

  double value(double t) const {
    double y = c + v * t;
    for (std::size_t k = 0; k < a.size(); ++k) y += a[k] * std::cos(w[k] * t + phi[k]);
    return y;
  }
  Jet<double> jet(double t) const {
    Jet<double> j;
    j.y = value(t);
    j.dy = v;
    for (std::size_t k = 0; k < a.size(); ++k) {
      j.dy -= a[k] * w[k] * std::sin(w[k] * t + phi[k]);
      j.d2y -= a[k] * w[k] * w[k] * std::cos(w[k] * t + phi[k]);
      j.scale0 += std::abs(a[k]);
      j.scale1 += std::abs(a[k] * w[k]);
      j.scale2 += std::abs(a[k] * w[k] * w[k]);
    }
    j.scale0 += std::abs(c) + std::abs(v * t);
    j.scale1 += std::abs(v);
    return j;
  }
  double third_bound() const {
    double b = 0;
    for (std::size_t k = 0; k < a.size(); ++k) b += std::abs(a[k]) * std::pow(w[k], 3);
    return b;
  }
  Return<double> search(double tau_end = std::numeric_limits<double>::infinity(),
                        std::size_t max_passes = 100000) const {
    ReturnBounds<double> bounds{third_bound(), tau_end};
    return first_return<double>([&](double t, bool) { return jet(t); }, jet(0), bounds, max_passes);
  }
  // Brute force: the first sign change on a grid of step h, then bisection.
  double first_root_brute(double t_max, double h) const {
    double prev = value(h * 1e-3);
    for (double t = h; t < t_max; t += h) {
      const double y = value(t);
      if (y < 0 && prev >= 0) {
        double lo = t - h, hi = t;
        for (int i = 0; i < 200; ++i) {
          const double mid = (lo + hi) / 2;
          (value(mid) >= 0 ? lo : hi) = mid;
        }
        return lo;
      }
      prev = y;
    }
    return std::numeric_limits<double>::infinity();
  }
};

}  // namespace

TEST(FirstPositiveRoot, MatchesBruteForce) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int trial = 0; trial < 4000; ++trial) {
    // Also quadratics (c3 = 0) and nearly quadratic cubics, where the closed-form first guess
    // (cubic_root_guess) loses its accuracy and the bracketing must carry the search.
    const double c3_scale = trial % 4 == 0 ? 0.0 : (trial % 4 == 1 ? 1e-9 : 1.0);
    const double c0 = std::abs(u(rng)) + 1e-3, c1 = u(rng), c2 = u(rng);
    const double c3 = c3_scale * std::abs(u(rng));
    auto f = [&](double d) { return c0 + c1 * d + c2 * d * d / 2 - c3 * d * d * d / 6; };
    const double root = first_positive_root(c0, c1, c2, c3);
    if (c3 == 0 && c2 > 0 && !(c1 < 0 && c1 * c1 > 2 * c2 * c0)) {  // a parabola above 0
      EXPECT_TRUE(std::isinf(root)) << trial;
      continue;
    }
    // No sign change before the returned point, and one right after it (at the point itself the
    // cubic is zero to rounding, whichever way it is evaluated).
    ASSERT_TRUE(std::isfinite(root)) << trial;
    for (int k = 0; k < 1000; ++k) ASSERT_GT(f(root * k / 1000.0), 0.0) << trial;
    const double scale =
        c0 + std::abs(c1 * root) + std::abs(c2 * root * root / 2) + c3 * root * root * root / 6;
    EXPECT_GT(f(root), -1e-14 * scale) << trial;
    EXPECT_LE(f(root * (1 + 1e-9) + 1e-300), 0.0) << trial;  // within 1e-9 (contract: 1e-12)
  }
  EXPECT_TRUE(std::isinf(first_positive_root(1.0, 1.0, 1.0, 0.0)));  // rises for ever
  // A safe point within 1e-12 of the root (a step need not be maximal to be safe).
  EXPECT_TRUE(near_relative(first_positive_root(1.0, -1.0, 0.0, 0.0), 1.0, 1e-11));
  EXPECT_LT(first_positive_root(1.0, -1.0, 0.0, 0.0), 1.0);
}

// The search's own cube root against the library's, over the range it handles itself and past
// it (zero, subnormal, huge, infinite and NaN arguments go to std::cbrt).
TEST(FirstReturn, CubeRootMatchesCbrt) {
  std::mt19937_64 gen(5);
  std::uniform_real_distribution<double> exponent(-300.0, 300.0);
  for (int i = 0; i < 20000; ++i) {
    const double x = std::pow(10.0, exponent(gen)) * (i % 2 ? -1.0 : 1.0);
    EXPECT_TRUE(near_relative(cube_root(x), std::cbrt(x), 2e-15)) << x;
  }
  for (const double x : {0.0, -0.0, 1e-310, -4e-320, 1e305, -1e308, 8.0, -27.0})
    EXPECT_TRUE(near_relative(cube_root(x), std::cbrt(x), 2e-15)) << x;
  EXPECT_EQ(cube_root(std::numeric_limits<double>::infinity()),
            std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(cube_root(std::numeric_limits<double>::quiet_NaN())));
}

TEST(FirstReturn, CosSinOfAThirdOfAnArccosMatchLibm) {
  double worst = 0;
  const auto check = [&](double a) {
    double c, s;
    cos_sin_third_acos(a, c, s);
    const double phi = std::acos(a) / 3;
    worst = std::max({worst, std::abs(c - std::cos(phi)), std::abs(s - std::sin(phi))});
  };
  for (int i = 0; i <= 200000; ++i) check(-1.0 + i * 1e-5);
  for (double e = 1e-16; e < 1e-2; e *= 1.5) {  // near the ends, where sqrt(1 - a^2) is steep
    check(-1.0 + e);
    check(1.0 - e);
  }
  EXPECT_LT(worst, 1e-15);
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", worst);
  RecordProperty("worst", text);
}

TEST(FirstReturn, SinusoidReturnsAfterHalfPeriod) {
  // y = (v/w) sin(w t): leaves at speed v, back at pi/w with speed v.
  Signal s;
  s.a = {2.0 / 3.0};
  s.w = {3.0};
  s.phi = {-std::numbers::pi / 2};
  const Return<double> r = s.search();
  ASSERT_EQ(r.outcome, ReturnOutcome::impact);
  EXPECT_TRUE(near_relative(r.tau, std::numbers::pi / 3, 1e-14));
  EXPECT_TRUE(near_relative(r.speed, 2.0, 1e-13));
  EXPECT_EQ(r.grazes, 0u);
}

TEST(FirstReturn, FindsTheFirstOfManyRootsOnRandomSignals) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  int checked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Signal s;
    const int terms = 2 + trial % 6;
    for (int k = 0; k < terms; ++k) {
      s.a.push_back(std::pow(u(rng), 2) / (k + 1));
      s.w.push_back(0.2 + 10 * u(rng));
      s.phi.push_back(2 * std::numbers::pi * u(rng));
    }
    s.c = -s.value(0);  // starts on the wall
    s.v = 0.3 * u(rng) - 0.1;
    if (s.jet(0).dy <= 1e-3) continue;  // must be leaving
    const double truth = s.first_root_brute(40.0, 1e-4);
    const Return<double> r = s.search(40.0);
    if (std::isinf(truth)) {
      EXPECT_NE(r.outcome, ReturnOutcome::impact) << trial;
      continue;
    }
    ASSERT_EQ(r.outcome, ReturnOutcome::impact) << trial << " truth " << truth;
    EXPECT_TRUE(near_absolute(r.tau, truth, 1e-9)) << trial;
    EXPECT_TRUE(near_relative(r.speed, -s.jet(truth).dy, 1e-6)) << trial;
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

// A minimum of depth delta at tau = pi/w: y = A (1 + cos w tau) + delta.
TEST(FirstReturn, GrazingDecidedByTheRoundingBandOnBothSides) {
  const double A = 0.5, w = 2.0;
  auto signal = [&](double delta) {
    Signal s;
    s.a = {A};
    s.w = {w};
    s.phi = {0.0};
    s.c = A + delta;
    return s;
  };
  const double tau_end = 1.5 * std::numbers::pi / w;  // proved clear after this (given)
  const double band = rounding_band * std::numeric_limits<double>::epsilon() * 2 * A;
  // Clearly above: no contact.
  Return<double> r = signal(1e-9).search(tau_end);
  EXPECT_EQ(r.outcome, ReturnOutcome::receded);
  EXPECT_EQ(r.grazes, 0u);
  // Clearly below: a real, slow impact at the exact crossing, speed sqrt(2 |delta| A w^2).
  const double delta = -1e-9;
  r = signal(delta).search(tau_end);
  ASSERT_EQ(r.outcome, ReturnOutcome::impact);
  const double crossing = std::acos(-1 - delta / A) / w;
  EXPECT_TRUE(near_absolute(r.tau, crossing, 1e-12));
  EXPECT_TRUE(near_relative(r.speed, std::sqrt(-2 * delta * A) * w, 1e-4));
  // Within the band: a graze (no impulse) or an impact too slow to matter, never a miss of a
  // deeper crossing, never a stall.
  for (double d : {0.0, 0.5 * band, -0.5 * band}) {
    r = signal(d).search(tau_end);
    ASSERT_NE(r.outcome, ReturnOutcome::horizon) << d;
    if (r.outcome == ReturnOutcome::impact) {
      EXPECT_LT(r.speed, 1e-5) << d;
    } else {
      EXPECT_EQ(r.grazes, 1u) << d;
    }
  }
  // Just outside the band on each side the answer is sharp.
  EXPECT_EQ(signal(4 * band).search(tau_end).outcome, ReturnOutcome::receded);
  EXPECT_EQ(signal(-4 * band).search(tau_end).outcome, ReturnOutcome::impact);
}

TEST(FirstReturn, RecedesAndGivesUpHonestly) {
  Signal s;  // moving away with a small wobble: never returns
  s.v = 1.0;
  s.a = {0.1};
  s.w = {5.0};
  s.phi = {-std::numbers::pi / 2};
  EXPECT_EQ(s.search(0.2 / 1.0).outcome, ReturnOutcome::receded);
  Signal still;  // bounded away from the wall but no c.m. drift: no proof possible
  still.c = 1.0;
  still.a = {0.5};
  still.w = {1.0};
  still.phi = {0.0};
  const Return<double> r = still.search(std::numeric_limits<double>::infinity(), 500);
  EXPECT_EQ(r.outcome, ReturnOutcome::horizon);
  EXPECT_EQ(r.passes, 500u);
}

// exp_upper bounds e^x from above without libm: never below it over the range the models' scales
// meet (omega_max r up to ~700), and tight where it matters (a few % for x <= 30).
TEST(FirstReturn, ExpUpperBoundsTheExponential) {
  double worst_tight = 0;
  for (int i = 0; i <= 700000; ++i) {
    const double x = i * 1e-3;
    const double bound = exp_upper(x), e = std::exp(x);
    ASSERT_GE(bound, e) << "x = " << x;
    if (x <= 30) worst_tight = std::max(worst_tight, bound / e - 1);
  }
  EXPECT_LT(worst_tight, 0.03) << worst_tight;
}
