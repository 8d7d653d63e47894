// The fast path (modal_state.hpp: anchored phases, Taylor models) against the reference search,
// and the thread-count determinism of the block-parallel passes.
#include <gtest/gtest.h>
#include <omp.h>
#include <quadmath.h>

#include <array>
#include <cmath>
#include <numbers>
#include <random>

#include "engine/modal_state.hpp"
#include "restitution/chain_file.hpp"
#include "restitution/hard_wall.hpp"
#include "support.hpp"

using namespace restitution;
using namespace restitution::engine;
using restitution::testing::near_absolute;

namespace {
HardWallResult run(const Chain& c, bool fast) {
  HardWallOptions o;
  o.engine = HardWallEngine::modes;  // the modes engine's fast path, also above the crossover
  o.reference = !fast;
  return hard_wall(c, spectrum(c), o);
}
}  // namespace
// Same eta to 1e-12 on chains whose dynamics is not chaotic (on chaotic ones, e.g. long random
// chains, any two valid double computations part ways; README.md).
TEST(FastPath, GivesTheReferenceEta) {
  const Chain diatomic = chain_from_json(R"({"springs": [1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1],
                                            "masses": [1,3,1,3,1,3,1,3,1,3,1,3,1,3,1,3,1,3,1,3]})");
  // homogeneous(600, 0.05): every omega_j < 1, where a bound B_9 with omega^9 for omega^8 (a bug
  // once) would fall short of |y^(9)|.
  for (const Chain& c :
       {homogeneous(9, 8.0), homogeneous(100), homogeneous(1000), homogeneous(600, 0.05),
        homogeneous(4000), cushioned(33, 0.2), cushioned(101, 0.2), cushioned(333, 0.2), diatomic,
        random_chain(20, 1, 0.5, 0.3)}) {
    const HardWallResult ref = run(c, false), fast = run(c, true);
    EXPECT_EQ(fast.collisions, ref.collisions) << c.name;
    EXPECT_TRUE(near_absolute(fast.eta, ref.eta, 1e-12)) << c.name;
    EXPECT_LT(fast.energy_error, 1e-12) << c.name;
  }
}

// Stiff chains, where e^{omega_max r} makes a model's rounding term large away from its centre:
// taken once as the wall's rounding band, it let the search step over impacts (cushioned(1001,
// 0.01): 101100 impacts on the fast path against 791, eta 0.597 against 0.661). Measured now:
// the same 791 and 821 impacts, eta 2.9e-14 and 1.2e-11 apart (0.05 is mildly chaotic).
TEST(FastPath, MissesNoImpactOnStiffCushions) {
  for (const double ratio : {0.01, 0.05}) {
    const Chain c = cushioned(1001, ratio);
    const HardWallResult ref = run(c, false), fast = run(c, true);
    EXPECT_EQ(fast.collisions, ref.collisions) << c.name;
    EXPECT_EQ(fast.stop_reason, StopReason::receded) << c.name;
    EXPECT_TRUE(near_absolute(fast.eta, ref.eta, 1e-10)) << c.name;
  }
}

// Held back: eta of homogeneous(10^4) from the whole mapping in long double (`restitution hard
// --n 10000 --precision extended`, 95 s here; 0.998612537660373 at velocity 1.5), on the
// correctly rounded closed-form spectrum. Rescaling the approach speed changes every rounding but
// not eta: measured errors of the fast path 1.0e-13 (velocity 1), 8.0e-14 (0.7), 7.7e-14 (1.5).
// The earlier libm spectrum, whose g_j were off by up to ~10^3 ulp near the top of the band,
// moved this eta by -1.9e-13 (held back then: 0.9986125376601792; fast path -5.4e-14, 7.1e-14,
// 1.0e-13 from it). With the x87 anchor series and head -1.4e-13, 2.3e-14, 1.2e-14 (old
// spectrum). With anchors rotated into place by a series (an earlier version) the errors were
// -3.1e-13 and -1.2e-13 at 1 and 1.5: one-signed, coherent.
TEST(FastPath, MatchesTheLongDoubleEtaAtTenThousand) {
  const double held_back = 0.9986125376603687;
  const Chain c = homogeneous(10000);
  const Spectrum s = spectrum(c);
  for (const double v : {1.0, 0.7, 1.5}) {
    HardWallOptions o;
    o.engine = HardWallEngine::modes;
    o.velocity = v;
    const double eta = hard_wall(c, s, o).eta;
    EXPECT_TRUE(near_absolute(eta, held_back, 2.5e-13)) << "velocity " << v << ": " << eta;
  }
}

// On the homogeneous plateau the fast path is what runs: about one pass per impact.
TEST(FastPath, EngagesOnThePlateau) {
  const HardWallResult r = run(homogeneous(2000), true);
  const double per_impact = static_cast<double>(r.passes) / static_cast<double>(r.collisions);
  EXPECT_LT(per_impact, 1.2) << per_impact;
  EXPECT_GT(
      static_cast<double>(run(homogeneous(2000), false).passes) / static_cast<double>(r.collisions),
      5.0);
}

// The long-double head's impulse (double-double where the CPU has FMA, kick_head_dd; else x87)
// against the state carried wholly in long double, both driven through the same impacts (times
// and speeds given, not searched): a head mode's amplitude depends on nothing else, so the two
// differ only by rounding. 11 head modes (not a whole number of 8-lane vectors), 60 impacts on
// and off an anchor, the intervals jittered as on a plateau.
TEST(ModalState, HeadAmplitudesAgreeWithLongDouble) {
  const Chain c = homogeneous(1500);  // head: 1500 / 128 = 11 modes
  const Spectrum s = spectrum(c);
  // Largest difference over the head modes, relative to their largest amplitude, with the
  // default head and with none (those modes then in double like the tail).
  const auto worst_difference = [&](std::size_t head) {
    ModalState<double> fast(c, s, 1.0, head);
    ModalState<long double> wide(c, s, 1.0);
    fast.impact(0.0, 1.0);
    wide.impact(0.0L, 1.0L);
    double worst = 0, scale = 0;
    for (int p = 0; p < 60; ++p) {
      const double tau = 2.2995 + 0.004 * std::sin(1.7 * p) + (p % 20 == 19 ? 0.05 : 0.0);
      const double speed = 1.15 + 0.01 * std::cos(0.9 * p);
      fast.impact(tau, speed);
      wide.impact(static_cast<long double>(tau), static_cast<long double>(speed));
      for (std::size_t j = 1; j <= 11; ++j) {
        worst = std::max({worst, std::abs(fast.amplitude_re(j) - wide.amplitude_re(j)),
                          std::abs(fast.amplitude_im(j) - wide.amplitude_im(j))});
        scale = std::max(scale, std::sqrt(2 * wide.mode_energy(j)));
      }
    }
    return worst / scale;
  };
  const double with_head = worst_difference(automatic_head);
  const double without = worst_difference(0);
  // Read out rounded to double (amplitude_re). Measured: 1.1e-17 with the head, 1.0e-15 without.
  EXPECT_LT(with_head, 1e-16) << with_head;
  EXPECT_GT(without, 10 * with_head) << without << " vs " << with_head;
}

// The head grows as n / 128 (8 to 2048 modes) and is carried in whole SIMD vectors, so that the
// tail's pass starts on a vector boundary (at n = 10^5 a head of 781 modes cost 3.4 s, 768 1.4 s):
// asking for 13 modes gives 16, bit for bit.
TEST(ModalState, HeadGrowsWithNInWholeVectors) {
  EXPECT_EQ(ModalState<double>::default_extended_modes(255), 0u);
  EXPECT_EQ(ModalState<double>::default_extended_modes(1000), 8u);
  EXPECT_EQ(ModalState<double>::default_extended_modes(100000), 781u);
  EXPECT_EQ(ModalState<double>::default_extended_modes(10000000), 2048u);
  const Chain c = homogeneous(600, 1.0);
  const Spectrum s = spectrum(c);
  HardWallOptions thirteen, sixteen;
  thirteen.extended_modes = 13;
  sixteen.extended_modes = 16;
  EXPECT_EQ(hard_wall(c, s, thirteen).eta, hard_wall(c, s, sixteen).eta);
}
