// The exact answer for any wall kind (exact.hpp) is the solvers' own, with their stop reason.
#include <gtest/gtest.h>

#include "restitution/exact.hpp"
#include "restitution/hard_wall.hpp"
#include "restitution/soft_wall.hpp"

using namespace restitution;

TEST(Exact, EachWallIsItsSolver) {
  const Chain c = cushioned(33, 0.2);
  const Spectrum s = spectrum(c);
  const ExactResult hard = exact_eta(c, WallKind::hard, 0.0, 1.0);
  const HardWallResult h = hard_wall(c, s);
  EXPECT_EQ(hard.eta, h.eta);
  EXPECT_EQ(hard.collisions, h.collisions);
  EXPECT_EQ(hard.stop_reason, StopReason::receded);
  SoftWallOptions o;
  o.zeta = 5.0;
  const ExactResult soft = exact_eta(c, WallKind::soft, 5.0, 1.0);
  const SoftWallResult r = soft_wall(c, s, o);
  EXPECT_EQ(soft.eta, r.eta);
  EXPECT_EQ(soft.collisions, r.collisions);
  const ExactResult well = exact_eta(c, WallKind::well, 5.0, 1.0);
  EXPECT_EQ(well.eta, harmonic_well(c, s, 5.0).eta);
  EXPECT_EQ(well.stop_reason, StopReason::half_period);
}
