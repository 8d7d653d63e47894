// The cushioned chain's continuum limit (src/reproduce/rod_model.hpp) against its closed forms,
// its own grid, and the exact discrete engine: three things that can disagree with it.
#include <gtest/gtest.h>

#include <cmath>

#include "reproduce/rod_model.hpp"
#include "restitution/chain.hpp"
#include "restitution/hard_wall.hpp"
#include "restitution/spectrum.hpp"

using namespace restitution;
using namespace restitution::reproduction;

TEST(RodModel, RigidStiffHalfEndsTheMainContactAtOnePlusLn4Over2) {
  const RodContact c = cushion_rods(1e-6);
  EXPECT_NEAR(c.main_end, 1 + std::log(4.0) / 2, 2e-3);
  EXPECT_NEAR(rigid_main_contact_end, 1 + std::log(4.0) / 2, 1e-15);
  ASSERT_EQ(c.contacts.size(), 2u);  // the re-contact after the gap
  EXPECT_GT(c.contacts[1].first - c.main_end, 0.3);
}

TEST(RodModel, EqualHalvesAreOneRodWithTheRoundTripOfTw) {
  // k_w = k_s: a homogeneous rod of transit T_w/2 per half, contact 2 T_w (T = 2 n sqrt(m/k)).
  const RodContact c = cushion_rods(1.0);
  ASSERT_EQ(c.contacts.size(), 1u);
  EXPECT_NEAR(c.contact_time, 2.0, 1e-4);
}

TEST(RodModel, IndependentOfTheGrid) {
  for (double ratio : {0.2, 0.05, 0.01}) {
    const RodContact coarse = cushion_rods(ratio, 4.0, 10000),
                     fine = cushion_rods(ratio, 4.0, 40000);
    EXPECT_NEAR(coarse.contact_time, fine.contact_time, 5e-4) << ratio;
    EXPECT_NEAR(coarse.main_end, fine.main_end, 5e-4) << ratio;
  }
}

TEST(RodModel, AgreesWithTheExactDiscreteChain) {
  for (double ratio : {0.2, 0.05}) {
    const Chain c = cushioned(1001, ratio);
    const HardWallResult r = hard_wall(c, spectrum(c));
    const double T_w = 1001.0 / std::sqrt(c.springs.front());
    EXPECT_NEAR(r.contact_time / T_w / cushion_rods(ratio).contact_time, 1.0, 0.01) << ratio;
  }
}

TEST(RodModel, EqualHalvesReboundElastically) {
  // One uniform rod hitting a wall returns with its speed (St Venant): eta = 1.
  EXPECT_NEAR(cushion_rods(1.0).eta, 1.0, 1e-3);
}

TEST(RodModel, EtaIndependentOfTheGrid) {
  for (double ratio : {0.2, 0.05, 0.01}) {
    const double coarse = cushion_rods(ratio, 4.0, 10000).eta,
                 fine = cushion_rods(ratio, 4.0, 40000).eta;
    EXPECT_NEAR(coarse, fine, 5e-4) << ratio;
    EXPECT_GT(fine, 0.0) << ratio;
    EXPECT_LT(fine, 1.0) << ratio;
  }
}

TEST(RodModel, TheEngineApproachesTheRodsEta) {
  // The discrete chain's eta at two sizes: the larger one closer to the continuum, within 0.05.
  const double rods = cushion_rods(0.2).eta;
  double gap[2];
  int k = 0;
  for (std::size_t n : {1001u, 10001u}) {
    const Chain c = cushioned(n, 0.2);
    gap[k++] = std::abs(hard_wall(c, spectrum(c)).eta - rods);
  }
  EXPECT_LE(gap[1], gap[0]);
  EXPECT_LE(gap[1], 0.05);
}
