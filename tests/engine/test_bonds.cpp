// The nonlinear bond evaluators (engine/bonds.hpp): tensions are the energies' derivatives, the
// energies' minima are at r = 0 with stiffness k, and the stiffness floors behind the end proof
// are floors on a dense grid of the stretches their energy allows.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "engine/bonds.hpp"

using namespace restitution::engine;

namespace {

const double k[] = {1.3};
const double toda_a[] = {0.65}, toda_b[] = {2.0};  // a b = k
const double eps[] = {1.3 / 72.0};                 // 72 eps / l^2 = k at l = 1

struct Named {
  std::string name;
  std::function<double(double)> tension, energy;
  std::function<double(double)> floor;  // stiffness_floor(0, E)
};

std::vector<Named> bonds() {
  const FpuAlphaBond alpha{k, 0.7}, alpha_neg{k, -0.7};
  const FpuBetaBond beta{k, 2.0}, beta_neg{k, -0.5};
  const TodaBond toda{toda_a, toda_b};
  const LennardJonesBond lj{eps, 1.0};
  const HertzBond hertz{k};
  std::vector<Named> out;
  const auto add = [&](const std::string& name, const auto& b) {
    out.push_back({name, [b](double r) { return b.tension(0, r); },
                   [b](double r) { return b.energy(0, r); },
                   [b](double e) { return b.stiffness_floor(0, e); }});
  };
  add("fpu-alpha", alpha);
  add("fpu-alpha-", alpha_neg);
  add("fpu-beta", beta);
  add("fpu-beta-", beta_neg);
  add("toda", toda);
  add("lennard-jones", lj);
  add("hertz", hertz);
  return out;
}

}  // namespace

TEST(Bonds, TensionIsTheEnergysDerivative) {
  for (const Named& b : bonds()) {
    EXPECT_EQ(b.energy(0.0), 0.0) << b.name;
    for (double r : {-0.3, -0.05, -1e-3, 1e-3, 0.05, 0.3}) {
      const double h = 1e-6;
      const double numeric = (b.energy(r + h) - b.energy(r - h)) / (2 * h);
      EXPECT_NEAR(b.tension(r), numeric, 1e-7 * (1 + std::abs(numeric))) << b.name << " r " << r;
    }
    if (b.name != "hertz") {  // small-stretch stiffness k
      EXPECT_NEAR(b.tension(1e-7) / 1e-7, k[0], 1e-5) << b.name;
      EXPECT_GE(b.energy(0.01), 0.0) << b.name;
    }
  }
}

// V(r) >= kappa r^2 / 2 wherever V(r) <= E on the piece around 0, for energies from tiny to
// near the barriers; no floor where the piece is unbounded.
TEST(Bonds, StiffnessFloorsAreFloors) {
  for (const Named& b : bonds()) {
    for (double e : {1e-8, 1e-4, 1e-2, 0.1}) {
      const double kappa = b.floor(e);
      if (b.name == "hertz") {
        EXPECT_EQ(kappa, 0.0);
        continue;
      }
      if (kappa == 0.0) continue;  // no proof claimed
      EXPECT_LE(kappa, k[0]) << b.name;
      for (const double side : {-1.0, 1.0}) {
        for (int i = 1; i <= 20000; ++i) {
          const double r = side * 1e-4 * i * std::sqrt(e);
          const double v = b.energy(r);
          if (!(v <= e)) break;  // the edge of the piece
          ASSERT_GE(v, 0.5 * kappa * r * r * (1 - 1e-12)) << b.name << " E " << e << " r " << r;
        }
      }
    }
  }
  // Past the barrier a bond can break: no floor. fpu-alpha's barrier is k^3 / (6 alpha^2).
  const FpuAlphaBond alpha{k, 0.7};
  EXPECT_GT(alpha.stiffness_floor(0, 0.5 * std::pow(k[0], 3) / (6 * 0.49)), 0.0);
  EXPECT_EQ(alpha.stiffness_floor(0, 2.0 * std::pow(k[0], 3) / (6 * 0.49)), 0.0);
  const LennardJonesBond lj{eps, 1.0};
  EXPECT_GT(lj.stiffness_floor(0, 0.9 * eps[0]), 0.0);
  EXPECT_EQ(lj.stiffness_floor(0, 1.1 * eps[0]), 0.0);  // above the well depth: dissociation
}

// The floor's argument (bonds.hpp) needs 2 V(r) / r^2 decreasing for toda and Lennard-Jones.
TEST(Bonds, EnergyOverStretchSquaredDecreasesForTodaAndLennardJones) {
  const TodaBond toda{toda_a, toda_b};
  const LennardJonesBond lj{eps, 1.0};
  double last_toda = INFINITY, last_lj = INFINITY;
  for (int i = -9999; i <= 200000; ++i) {
    const double r = 1e-4 * i;
    if (i == 0) continue;
    const double t = 2 * toda.energy(0, r) / (r * r), l = 2 * lj.energy(0, r) / (r * r);
    if (i != 1) {
      ASSERT_LE(t, last_toda * (1 + 1e-9)) << r;
      ASSERT_LE(l, last_lj * (1 + 1e-9)) << r;
    }
    last_toda = t;
    last_lj = l;
  }
}
