// Two chains colliding (collide.hpp): mirror symmetry with the hard wall, St Venant's limit for
// rods of unequal length, conservation laws, and an independent MD of the two chains.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "restitution/collide.hpp"
#include "restitution/errors.hpp"
#include "restitution/hard_wall.hpp"
#include "support.hpp"

using namespace restitution;
using restitution::testing::fitted_power;

// Two equal chains hitting head-on are a chain hitting a hard wall: the same eta, the same
// contacts at the same times, closing speeds w_p = 2 v_p of the wall problem at v_c = v_A / 2.
TEST(Collide, EqualChainsAreAHardWall) {
  for (const Chain& c : {homogeneous(2, 1.0), homogeneous(20, 1.0), homogeneous(101, 1.0),
                         cushioned(33, 0.2), random_chain(24, 5, 0.5, 0.3)}) {
    const HardWallResult wall = hard_wall(c, spectrum(c));
    CollideOptions o;
    o.velocity = 1.0;
    // B equal to A, mirrored: A's contact particle is its last, B's its first.
    const CollideResult r = collide(reversed(c), c, o);
    EXPECT_EQ(r.stop_reason, StopReason::receded) << c.name;
    EXPECT_NEAR(r.eta, wall.eta, 1e-12) << c.name;
    ASSERT_EQ(r.collisions, wall.collisions) << c.name;
    for (std::size_t p = 0; p < r.collisions; ++p) {
      EXPECT_NEAR(r.impact_times[p], wall.impact_times[p], 1e-9 * (1 + wall.impact_times[p]))
          << c.name << " p " << p;
      EXPECT_NEAR(r.impact_speeds[p], wall.impact_speeds[p], 1e-10) << c.name << " p " << p;
    }
    EXPECT_LT(r.energy_error, 1e-12) << c.name;
    EXPECT_LT(r.momentum_error, 1e-14) << c.name;
    // The c.m. frame: V_A' = -V_B' for equal chains, V_A' + V_B' = v_A.
    EXPECT_NEAR(r.velocity_a + r.velocity_b, 1.0, 1e-13) << c.name;
  }
}

// The frame does not matter: only v_A + v_B does (Galilean invariance).
TEST(Collide, OnlyTheClosingSpeedMatters) {
  const Chain a = cushioned(17, 0.3), b = homogeneous(40, 2.0);
  CollideOptions one;
  one.velocity = 1.0;
  CollideOptions split;
  split.velocity = 0.25;
  split.other_velocity = 0.75;
  const CollideResult r1 = collide(a, b, one), r2 = collide(a, b, split);
  EXPECT_NEAR(r1.restitution_coefficient, r2.restitution_coefficient, 1e-12);
  EXPECT_EQ(r1.collisions, r2.collisions);
  EXPECT_LT(r2.momentum_error, 1e-14);
}

// St Venant: rods of equal impedance, lengths L1 < L2: e = L1 / L2. Homogeneous chains with
// n1 / n2 = 1/2 and 1/3 approach it as n grows; the gap shrinks with a fitted power of n.
TEST(Collide, UnequalChainsApproachSaintVenant) {
  for (int ratio : {2, 3}) {
    std::vector<double> sizes, gaps;
    for (std::size_t n1 : {10u, 20u, 40u, 80u, 160u}) {
      const CollideResult r = collide(homogeneous(n1), homogeneous(ratio * n1));
      ASSERT_EQ(r.stop_reason, StopReason::receded);
      sizes.push_back(static_cast<double>(n1));
      gaps.push_back(std::abs(r.restitution_coefficient - 1.0 / ratio));
      RecordProperty("e_1_" + std::to_string(ratio) + "_n1_" + std::to_string(n1),
                     std::to_string(r.restitution_coefficient));
      EXPECT_LT(r.energy_error, 1e-12);
    }
    const double order = fitted_power(sizes, gaps);
    EXPECT_LT(gaps.back(), 0.05) << "n1/n2 = 1/" << ratio;
    EXPECT_LT(order, -0.3) << "n1/n2 = 1/" << ratio;  // it approaches
    RecordProperty("saint_venant_exponent_1_" + std::to_string(ratio), std::to_string(order));
  }
}

namespace {

// An independent check: velocity Verlet on both chains' particles, the contact an elastic
// collision of the two end masses located by linear interpolation of the gap within the step.
CollideResult two_chain_md(const Chain& a, const Chain& b, double va, double dt) {
  const std::size_t na = a.size(), n = na + b.size();
  std::vector<double> m(n), x(n), v(n), f(n);
  for (std::size_t i = 0; i < na; ++i) {
    m[i] = a.masses[i];
    x[i] = static_cast<double>(i) - static_cast<double>(na - 1);
    v[i] = va;
  }
  for (std::size_t i = 0; i < b.size(); ++i) {
    m[na + i] = b.masses[i];
    x[na + i] = static_cast<double>(i);
    v[na + i] = 0;
  }
  const auto forces = [&] {
    std::fill(f.begin(), f.end(), 0.0);
    for (std::size_t i = 0; i + 1 < na; ++i) {
      const double t = a.springs[i] * (x[i + 1] - x[i] - 1.0);
      f[i] += t;
      f[i + 1] -= t;
    }
    for (std::size_t i = 0; i + 1 < b.size(); ++i) {
      const double t = b.springs[i] * (x[na + i + 1] - x[na + i] - 1.0);
      f[na + i] += t;
      f[na + i + 1] -= t;
    }
  };
  const double mu = m[na - 1] * m[na] / (m[na - 1] + m[na]);
  CollideResult r;
  const auto contact = [&](double t) {
    const double w = v[na - 1] - v[na];
    if (w <= 0) return;
    const double j = 2 * mu * w;
    v[na - 1] -= j / m[na - 1];
    v[na] += j / m[na];
    r.impact_times.push_back(t);
  };
  contact(0.0);
  forces();
  double t = 0;
  for (std::size_t step = 0; step < 50'000'000; ++step) {
    for (std::size_t i = 0; i < n; ++i) v[i] += 0.5 * dt * f[i] / m[i];
    for (std::size_t i = 0; i < n; ++i) x[i] += dt * v[i];
    forces();
    for (std::size_t i = 0; i < n; ++i) v[i] += 0.5 * dt * f[i] / m[i];
    t += dt;
    if (x[na] - x[na - 1] < 0) contact(t);
    if (t > r.impact_times.back() + 20.0 * static_cast<double>(n)) break;  // long quiet
  }
  double pa = 0, ma = 0, pb = 0, mb = 0;
  for (std::size_t i = 0; i < na; ++i) {
    pa += m[i] * v[i];
    ma += m[i];
  }
  for (std::size_t i = na; i < n; ++i) {
    pb += m[i] * v[i];
    mb += m[i];
  }
  r.velocity_a = pa / ma;
  r.velocity_b = pb / mb;
  r.restitution_coefficient = (r.velocity_b - r.velocity_a) / va;
  r.collisions = r.impact_times.size();
  return r;
}

}  // namespace

TEST(Collide, AgreesWithMolecularDynamics) {
  const Chain a = cushioned(9, 0.4), b = random_chain(13, 3, 0.5, 0.5);
  const CollideResult exact = collide(a, b);
  const CollideResult coarse = two_chain_md(a, b, 1.0, 2e-3);
  const CollideResult md = two_chain_md(a, b, 1.0, 5e-4);
  EXPECT_EQ(md.collisions, exact.collisions);
  const double err_coarse =
      std::abs(coarse.restitution_coefficient - exact.restitution_coefficient);
  const double err = std::abs(md.restitution_coefficient - exact.restitution_coefficient);
  EXPECT_LT(err, 2e-3);
  EXPECT_LT(err, err_coarse);  // and converging to it
  RecordProperty("md_error", std::to_string(err));
  RecordProperty("md_error_coarse", std::to_string(err_coarse));
}

TEST(Collide, BadInputNamesTheField) {
  const auto field_of = [](const CollideOptions& o) {
    try {
      collide(homogeneous(4), homogeneous(5), o);
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("no error");
  };
  CollideOptions o;
  o.velocity = 0.0;
  EXPECT_EQ(field_of(o), "velocity");
  o.velocity = 1.0;
  o.other_velocity = -1.0;
  EXPECT_EQ(field_of(o), "other_velocity");
  o.other_velocity = std::nan("");
  EXPECT_EQ(field_of(o), "other_velocity");
}

// A refusal of the units names the quantity out of range, not one derived from it: extreme
// springs or masses of either chain, and of the two speeds the one that makes the closing speed.
TEST(Collide, RangeErrorsNameWhatWasGiven) {
  const auto field_of = [](const Chain& a, const Chain& b, double va, double vb) {
    CollideOptions o;
    o.velocity = va;
    o.other_velocity = vb;
    try {
      collide(a, b, o);
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("no error");
  };
  const Chain c = homogeneous(6);
  Chain light = random_chain(6, 2, 0.5, 0.3);
  light.masses[2] = 1e-300;
  EXPECT_EQ(field_of(c, homogeneous(6, 1e300), 1.0, 0.0), "other_springs");
  EXPECT_EQ(field_of(c, homogeneous(6, 1e-300), 1.0, 0.0), "other_springs");
  EXPECT_EQ(field_of(homogeneous(6, 1e300), c, 1.0, 0.0), "springs");
  EXPECT_EQ(field_of(c, light, 1.0, 0.0), "other_masses");
  EXPECT_EQ(field_of(light, c, 1.0, 0.0), "masses");
  EXPECT_EQ(field_of(c, c, 1e300, 0.0), "velocity");
  EXPECT_EQ(field_of(c, c, 1e-300, 0.0), "velocity");
  EXPECT_EQ(field_of(c, c, 1.0, 1e300), "other_velocity");
  EXPECT_EQ(field_of(c, c, 0.0, 1e-300), "other_velocity");
  // A tiny speed beside an ordinary one leaves an ordinary closing speed.
  EXPECT_EQ(field_of(c, c, 1.0, 1e-300), "no error");
}
