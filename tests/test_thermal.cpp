// Thermal initial states (thermal.hpp): the cold limit against the normal-mode engine, the
// sqrt(T) growth of the spread, super-rebounds (eta > 1) with Tasaki's bound of order 1,
// determinism per seed and conservation laws.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "restitution/collide.hpp"
#include "restitution/errors.hpp"
#include "restitution/hard_wall.hpp"
#include "restitution/md.hpp"
#include "restitution/soft_wall.hpp"
#include "restitution/thermal.hpp"
#include "support.hpp"

using namespace restitution;
using restitution::testing::fitted_power;

namespace {

ThermalSummary draws(const Chain& c, const Spectrum& s, double t, std::size_t n,
                     std::uint64_t seed = 1) {
  std::vector<double> eta, e;
  for (std::size_t i = 0; i < n; ++i) {
    const HardWallResult r = hard_wall_thermal(c, s, 1.0, t, seed + i);
    EXPECT_EQ(r.stop_reason, StopReason::receded);
    EXPECT_LT(r.energy_error, 1e-12);
    eta.push_back(r.eta);
    e.push_back(r.velocity_ratio);
  }
  return summarize_thermal(eta, e, t, c.total_mass(), 1.0);
}

}  // namespace

// T = 0 is the paper's experiment, started at a random distance: the event-driven kernel gives
// the normal-mode engine's eta and impacts.
TEST(Thermal, ColdLimitIsTheModeEngine) {
  for (const Chain& c : {homogeneous(2, 1.0), homogeneous(20, 1.0), homogeneous(100, 1.0),
                         cushioned(33, 0.2), random_chain(24, 5, 0.5, 0.3)}) {
    const Spectrum s = spectrum(c);
    const HardWallResult cold = hard_wall(c, s);
    const HardWallResult r = hard_wall_thermal(c, s, 1.0, 0.0, 7);
    EXPECT_NEAR(r.eta, cold.eta, 1e-12) << c.name;
    ASSERT_EQ(r.collisions, cold.collisions) << c.name;
    for (std::size_t p = 0; p < r.collisions; ++p)
      EXPECT_NEAR(r.impact_times[p], cold.impact_times[p], 1e-9 * (1 + cold.impact_times[p]));
  }
}

// At small T the draws spread as sqrt(T) about the cold eta (a linear response to amplitudes
// ~ sqrt(T)): the fitted exponent of eta_std against T is 1/2, and the mean stays at the cold
// value within its standard error.
TEST(Thermal, SpreadGrowsAsTheSquareRootOfT) {
  const Chain c = homogeneous(20, 1.0);
  const Spectrum s = spectrum(c);
  const double cold = hard_wall(c, s).eta;
  std::vector<double> temperatures, spreads;
  for (double t : {1e-10, 1e-9, 1e-8, 1e-7}) {
    const ThermalSummary d = draws(c, s, t, 200);
    temperatures.push_back(t);
    spreads.push_back(d.eta_std);
    EXPECT_NEAR(d.eta_mean, cold, 4.0 * d.eta_std / std::sqrt(200.0)) << t;
  }
  const double exponent = fitted_power(temperatures, spreads);
  EXPECT_NEAR(exponent, 0.5, 0.05);
  RecordProperty("spread_exponent", std::to_string(exponent));
}

// At T ~ m v_c^2 some draws rebound with more c.m. energy than they came with (eta > 1,
// Kuninaka & Hayakawa), and e - 1 stays of order sqrt(T / (M v_c^2)) (Tasaki).
TEST(Thermal, SuperReboundsWithinTasakisBound) {
  const Chain c = homogeneous(20, 1.0);
  const Spectrum s = spectrum(c);
  const ThermalSummary d = draws(c, s, 1.0, 400);
  EXPECT_GT(d.p_eta_above_1, 0.0);
  EXPECT_GT(d.tasaki_ratio, 0.05);
  EXPECT_LT(d.tasaki_ratio, 10.0);
  RecordProperty("p_eta_above_1", std::to_string(d.p_eta_above_1));
  RecordProperty("tasaki_ratio", std::to_string(d.tasaki_ratio));
}

TEST(Thermal, DeterministicPerSeed) {
  const Chain c = cushioned(17, 0.3);
  const Spectrum s = spectrum(c);
  const HardWallResult a = hard_wall_thermal(c, s, 1.0, 0.05, 42);
  const HardWallResult b = hard_wall_thermal(c, s, 1.0, 0.05, 42);
  const HardWallResult other = hard_wall_thermal(c, s, 1.0, 0.05, 43);
  EXPECT_EQ(a.eta, b.eta);
  EXPECT_EQ(a.impact_times, b.impact_times);
  EXPECT_NE(a.eta, other.eta);
  EXPECT_THROW(hard_wall_thermal(c, s, 1.0, -1.0, 1), InputError);
}

// Two thermal chains: momentum and energy conserved; the cold limit is the cold collision.
TEST(Thermal, TwoThermalChains) {
  // (Homogeneous chains: a cushioned B makes this pair sensitive, its e moving by ~1e-7 under a
  // change of frame in the last bits.)
  const Chain a = homogeneous(15, 1.0), b = homogeneous(21, 1.0);
  CollideOptions o;
  const CollideResult cold = collide(a, b, o);
  o.temperature = 1e-30;  // thermal path, vanishing amplitudes
  const CollideResult tiny = collide(a, b, o);
  EXPECT_NEAR(tiny.restitution_coefficient, cold.restitution_coefficient, 1e-12);
  EXPECT_EQ(tiny.collisions, cold.collisions);
  o.temperature = 0.3;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    o.seed = seed;
    const CollideResult r = collide(a, cushioned(21, 0.4), o);
    EXPECT_EQ(r.stop_reason, StopReason::receded);
    EXPECT_LT(r.energy_error, 1e-12);
    EXPECT_LT(r.momentum_error, 1e-14);
  }
}

// The one-sided soft wall from a thermal start: T = 0 is the cold run, and warm draws conserve
// energy and end proved.
TEST(Thermal, SoftWall) {
  for (const Chain& c : {homogeneous(9, 8.0), cushioned(15, 0.3), homogeneous(20, 1.0)}) {
    const Spectrum s = spectrum(c);
    for (double zeta : {0.5, 10.0}) {
      SoftWallOptions o;
      o.zeta = zeta;
      const SoftWallResult cold = soft_wall(c, s, o);
      const SoftWallResult t0 = soft_wall_thermal(c, s, zeta, 1.0, 0.0, 3);
      EXPECT_NEAR(t0.eta, cold.eta, 1e-12) << c.name << " zeta " << zeta;
      EXPECT_EQ(t0.collisions, cold.collisions) << c.name;
      EXPECT_NEAR(t0.contact_time, cold.contact_time, 1e-9) << c.name;
      const SoftWallResult warm = soft_wall_thermal(c, s, zeta, 1.0, 0.1, 3);
      EXPECT_EQ(warm.stop_reason, StopReason::receded);
      EXPECT_LT(warm.energy_error, 1e-12);
      EXPECT_NE(warm.eta, cold.eta);
    }
  }
}

// MD from the same draw (the eigenvectors of LAPACK, the same seed) against the exact solvers:
// one state, two methods that share nothing else.
TEST(Thermal, MdFromTheSameDrawAgrees) {
  const Chain c = homogeneous(20, 1.0);
  const Spectrum s = spectrum(c);
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    MdOptions o;
    o.integrator = Integrator::yoshida4;
    o.thermal = true;
    o.temperature = 0.1;
    o.seed = seed;
    const HardWallResult exact = hard_wall_thermal(c, s, 1.0, 0.1, seed);
    const MdResult md_hard = md(c, o);
    EXPECT_NEAR(md_hard.eta, exact.eta, 1e-9) << seed;
    EXPECT_EQ(md_hard.collisions, exact.collisions) << seed;
    EXPECT_NEAR(md_hard.contact_time, exact.contact_time, 1e-6) << seed;
    o.wall = WallKind::soft;
    o.zeta = 10.0;
    const SoftWallResult soft = soft_wall_thermal(c, s, 10.0, 1.0, 0.1, seed);
    const MdResult md_soft = md(c, o);
    EXPECT_NEAR(md_soft.eta, soft.eta, 1e-9) << seed;
    EXPECT_EQ(md_soft.collisions, soft.collisions) << seed;
  }
}

// Thermal states run in the units given; a refusal names the quantity out of range.
TEST(Thermal, RangeErrorsNameWhatWasGiven) {
  const auto field_of = [](const Chain& c, double velocity, double zeta) {
    try {
      if (zeta > 0)
        soft_wall_thermal(c, spectrum(c), zeta, velocity, 0.1, 1);
      else
        hard_wall_thermal(c, spectrum(c), velocity, 0.1, 1);
    } catch (const InputError& e) {
      return e.field();
    }
    return std::string("no error");
  };
  Chain light = homogeneous(6);
  light.masses[0] = 1e-20;
  for (double zeta : {0.0, 1.0}) {
    EXPECT_EQ(field_of(homogeneous(6, 1e300), 1.0, zeta * 1e300), "springs");
    EXPECT_EQ(field_of(homogeneous(6, 1e-30), 1.0, zeta * 1e-30), "springs");
    EXPECT_EQ(field_of(light, 1.0, zeta), "masses");
    EXPECT_EQ(field_of(homogeneous(6), 1e300, zeta), "velocity");
    EXPECT_EQ(field_of(homogeneous(6), 1.0, zeta), "no error");
  }
}
