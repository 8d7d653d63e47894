// Extreme units (engine/scaling.hpp). eta does not depend on the scale of the springs, the masses
// or the approach speed, so a run in extreme units must give the ordinary run's eta, with times
// scaled by sqrt(m/k); and every conversion must be a power of two.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/scaling.hpp"
#include "restitution/hard_wall.hpp"
#include "restitution/md.hpp"
#include "restitution/soft_wall.hpp"
#include "support.hpp"

using namespace restitution;
using restitution::testing::near_relative;

namespace {

Chain scaled_units(std::size_t n, double k, double m) {
  Chain c = homogeneous(n, k);
  for (double& x : c.masses) x = m;
  return c;
}

HardWallResult hard(const Chain& c, double velocity) {
  HardWallOptions o;
  o.velocity = velocity;
  return hard_wall(c, spectrum(c), o);
}

bool power_of_two(double x) {
  int e = 0;
  return std::frexp(x, &e) == 0.5;
}

// Units at the edges of the double range (springs near overflow, masses near underflow, speeds at
// both ends), and k, m, v outside the window together.
struct Units {
  double k, m, v;
};
constexpr Units extreme[] = {{1e308, 1, 1},         {1, 1e-308, 1}, {1, 1, 1e140},
                             {1, 1, 1e-150},        {3e300, 1, 1},  {1e-300, 1e-300, 1},
                             {1e200, 1e-200, 1e-20}};

}  // namespace

TEST(Scaling, OrdinaryInputsAreLeftAlone) {
  EXPECT_TRUE(engine::scaling_for(homogeneous(10), 1.0).identity());
  EXPECT_TRUE(engine::scaling_for(cushioned(33, 0.2), 1e-12, 1e6).identity());
  EXPECT_FALSE(engine::scaling_for(homogeneous(10, 1e308), 1.0).identity());
  EXPECT_FALSE(engine::scaling_for(homogeneous(10), 1e-100).identity());
}

TEST(Scaling, ConversionsArePowersOfTwo) {
  for (const Units& u : extreme) {
    const engine::Scaling s = engine::scaling_for(scaled_units(10, u.k, u.m), u.v);
    EXPECT_EQ(s.spring_exp % 2, 0);
    EXPECT_EQ(s.mass_exp % 2, 0);
    for (double f : {s.time(), s.frequency(), s.speed(), s.length(), s.mass(), s.energy()})
      EXPECT_TRUE(power_of_two(f)) << f;
    EXPECT_EQ(s.time() * s.frequency(), 1.0);
    // In the scaled units the run is an ordinary one.
    const Chain c = engine::scaled(scaled_units(10, u.k, u.m), s);
    EXPECT_TRUE(engine::scaling_for(c, std::ldexp(u.v, s.velocity_exp)).identity())
        << u.k << " " << u.m << " " << u.v;
  }
}

// Rounding differs between the runs (the scaled mantissas are not the ordinary ones), so eta is
// compared to 1e-13 relative: test_hard_wall's long-double comparison finds the double engine
// within ~1e-15 at this size.
TEST(Scaling, HardWallEtaIsTheOrdinaryOne) {
  const HardWallResult base = hard(homogeneous(10), 1.0);
  for (const Units& u : extreme) {
    const HardWallResult r = hard(scaled_units(10, u.k, u.m), u.v);
    EXPECT_EQ(r.stop_reason, StopReason::receded);
    EXPECT_EQ(r.collisions, base.collisions);
    EXPECT_TRUE(near_relative(r.eta, base.eta, 1e-13)) << u.k << " " << u.m << " " << u.v;
    EXPECT_TRUE(
        near_relative(r.contact_time * std::sqrt(u.k) / std::sqrt(u.m), base.contact_time, 1e-12));
    EXPECT_TRUE(near_relative(r.cm_velocity / u.v, base.cm_velocity, 1e-13));
  }
}

TEST(Scaling, SoftWallEtaIsTheOrdinaryOne) {
  SoftWallOptions o;
  o.zeta = 0.5;
  const Chain c = homogeneous(10);
  const SoftWallResult base = soft_wall(c, spectrum(c), o);
  for (const Units& u : extreme) {
    const Chain s = scaled_units(10, u.k, u.m);
    SoftWallOptions so;
    so.zeta = 0.5 * u.k;  // the same zeta / k
    so.velocity = u.v;
    const SoftWallResult r = soft_wall(s, spectrum(s), so);
    EXPECT_EQ(r.collisions, base.collisions);
    EXPECT_TRUE(near_relative(r.eta, base.eta, 1e-13)) << u.k << " " << u.m << " " << u.v;
  }
}

// MD integrates displacements, so its eta does not depend on how small the motion is against
// the spacing: the same steps (dt in units of sqrt(m/k)) give the same eta to rounding.
TEST(Scaling, MdEtaIsTheOrdinaryOne) {
  const MdResult base = md(homogeneous(9));
  for (const Units& u : extreme) {
    MdOptions o;
    o.velocity = u.v;
    const MdResult r = md(scaled_units(9, u.k, u.m), o);
    EXPECT_EQ(r.stop_reason, StopReason::receded);
    EXPECT_EQ(r.collisions, base.collisions);
    EXPECT_TRUE(near_relative(r.eta, base.eta, 1e-12)) << u.k << " " << u.m << " " << u.v;
  }
  // Slow approach, ordinary units (no scaling): the motion is 1e-12 of the spacing.
  for (double v : {1e-6, 1e-12}) {
    MdOptions o;
    o.velocity = v;
    EXPECT_TRUE(near_relative(md(homogeneous(9), o).eta, base.eta, 1e-12)) << v;
  }
}

// Units whose lengths or energies no double can hold are refused, naming the speed and its range:
// here lengths 1e-450; with unit masses, v = 1e200 gives energies 1e401.
TEST(Scaling, UnrepresentableUnitsAreRefused) {
  EXPECT_THROW(engine::scaling_for(homogeneous(10), 1e200), InputError);
  EXPECT_THROW(engine::scaling_for(homogeneous(10), 1e-200), InputError);
  const Chain c = scaled_units(10, 1e200, 1e-200);  // sqrt(m/k) = 1e-200
  try {
    engine::scaling_for(c, 1e-250);  // lengths 1e-450, energies 1e-699
    FAIL() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "velocity");
  }
  EXPECT_THROW(hard(c, 1e-250), InputError);
  MdOptions o;
  o.velocity = 1e-250;
  EXPECT_THROW(md(c, o), InputError);
}

// n = 2 has eta = 1 exactly (docs/numerics.md); k = 1e300 made MD run to its horizon.
TEST(Scaling, StiffPairInMd) {
  MdOptions o;
  const MdResult r = md(homogeneous(2, 1e300), o);
  EXPECT_EQ(r.stop_reason, StopReason::receded);
  EXPECT_EQ(r.collisions, 2u);
  EXPECT_TRUE(near_relative(r.eta, 1.0, 1e-5)) << r.eta;  // Verlet's O(dt^2), dt = 0.001 sqrt(m/k)
  EXPECT_TRUE(near_relative(r.eta, md(homogeneous(2)).eta, 1e-12));
}
