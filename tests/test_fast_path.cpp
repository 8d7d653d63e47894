// The fast path (modal_state.hpp: anchored phases, Taylor models) against the reference search,
// and the thread-count determinism of the block-parallel passes.
#include <gtest/gtest.h>
#include <omp.h>
#include <quadmath.h>

#include <array>
#include <cmath>
#include <numbers>
#include <random>

#include "restitution/hard_wall.hpp"
#include "restitution/io.hpp"
#include "support.hpp"

using namespace restitution;
using restitution::testing::near_absolute;

namespace {
HardWallResult run(const Chain& c, bool fast) {
  HardWallOptions o;
  o.fast_path = fast;
  return run_hard_wall(c, spectrum(c), o);
}
}  // namespace

// Same eta to 1e-12 on chains whose dynamics is not chaotic (on chaotic ones, e.g. long random
// chains, any two valid double computations part ways; README.md).
TEST(FastPath, GivesTheReferenceEta) {
  const Chain diatomic = chain_from_json(R"({"springs": [1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1,1],
                                            "masses": [1,3,1,3,1,3,1,3,1,3,1,3,1,3,1,3,1,3,1,3]})");
  // homogeneous(600, 0.05): every omega_j < 1, where a bound B_9 with omega^9 for omega^8 (a bug
  // once) would fall short of |y^(9)|.
  for (const Chain& c : {homogeneous(9, 8.0), homogeneous(100), homogeneous(1000),
                         homogeneous(600, 0.05),
                         homogeneous(4000), cushioned(33, 0.2), cushioned(101, 0.2),
                         cushioned(333, 0.2), diatomic, random_chain(20, 1, 0.5, 0.3)}) {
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
    o.velocity = v;
    const double eta = run_hard_wall(c, s, o).eta;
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

// Blocks run on threads for n >= 12288, combined in a fixed order: bit-identical eta.
TEST(FastPath, BitIdenticalForAnyThreadCount) {
  const Chain c = homogeneous(16000);
  ASSERT_GE(mode_blocks(0, c.size()), parallel_blocks);
  const Spectrum s = spectrum(c);
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const HardWallResult one = run_hard_wall(c, s);
  omp_set_num_threads(2);
  const HardWallResult two = run_hard_wall(c, s);
  omp_set_num_threads(saved);
  EXPECT_EQ(one.eta, two.eta);
  EXPECT_EQ(one.impact_times, two.impact_times);
  EXPECT_EQ(one.impact_speeds, two.impact_speeds);
  // The general spectrum: fixed blocks of eigenvalue indices on the threads, whichever runs them.
  const Chain r = random_chain(3000, 3, 0.5, 0.5);
  omp_set_num_threads(1);
  const Spectrum a = general_spectrum(r);
  omp_set_num_threads(2);
  const Spectrum b = general_spectrum(r);
  omp_set_num_threads(saved);
  EXPECT_EQ(a.g, b.g);
  EXPECT_EQ(a.omega, b.omega);
}

// The long-double head's impulse (double-double where the CPU has FMA, kick_head_dd; else x87)
// against the state carried wholly in long double, both driven through the same impacts (times
// and speeds given, not searched): a head mode's amplitude depends on nothing else, so the two
// differ only by rounding. 11 head modes (not a whole number of 8-lane vectors), 60 impacts on
// and off an anchor, the intervals jittered as on a plateau.
TEST(FastPath, HeadAmplitudesAgreeWithLongDouble) {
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
  const double with_head = worst_difference(ModalState<double>::automatic_extended_modes);
  const double without = worst_difference(0);
  // Read out rounded to double (amplitude_re). Measured: 1.1e-17 with the head, 1.0e-15 without.
  EXPECT_LT(with_head, 1e-16) << with_head;
  EXPECT_GT(without, 10 * with_head) << without << " vs " << with_head;
}

// The double anchor's phases (cos_sin_dd, vectorised) against quad precision at the exact
// argument omega tau_B: homogeneous-chain frequencies at plateau intervals, and a wide range of
// both (up to omega tau_B ~ 10^8, where lanes beyond 2^24 take the long-double path, whose
// argument omega tau_B is rounded to long double).
TEST(FastPath, AnchorPhasesAreDoubleDouble) {
  if (!anchor_phases_double_double()) GTEST_SKIP() << "library built without FMA: long double";
  ModeArrays<double> modes;
  for (int j = 1; j <= 4000; ++j) {
    modes.omega.push_back(j <= 1000 ? 2 * std::sin(j * std::numbers::pi / 2002)
                                    : std::pow(10.0, -3 + 8.0 * (j - 1000) / 3000));
  }
  Anchor<double> anchor;
  double worst = 0, worst_large = 0;
  for (const double tau : {0.37, 2.2995414380376, 2.3, 7.7, 1234.5}) {
    anchor_pass(modes, anchor, tau, 0, modes.size());
    for (std::size_t j = 0; j < modes.size(); ++j) {
      const __float128 x = static_cast<__float128>(modes.omega[j]) * tau;  // exact
      const __float128 c = static_cast<__float128>(anchor.b_cos[j]) + anchor.b_cos_lo[j];
      const __float128 s = static_cast<__float128>(anchor.b_sin[j]) + anchor.b_sin_lo[j];
      const double err = std::max(static_cast<double>(fabsq(c - cosq(x))),
                                  static_cast<double>(fabsq(s - sinq(x))));
      if (modes.omega[j] * tau < 0x1p24) {
        worst = std::max(worst, err);
      } else {
        worst_large = std::max(worst_large, err / static_cast<double>(x));
      }
    }
  }
  EXPECT_LT(worst, 2e-21) << worst;              // measured 2.5e-22 (long double: ~1e-19)
  EXPECT_LT(worst_large, 2e-19) << worst_large;  // per unit argument: its long-double rounding
}

// The anchor pass's own long-double cos and sin (mode_sums.hpp) against the C library's, over
// the arguments omega tau_B it meets (0 to beyond 10^6 for long flights of stiff chains).
TEST(FastPath, LongDoubleCosSinMatchLibm) {
  long double worst = 0;
  for (int i = 0; i <= 200000; ++i) {
    const long double x = i < 100000 ? i * 1e-4L : std::pow(10.0L, (i - 100000) * 6e-5L);
    long double c, s;
    cos_sin_long(x, c, s);
    worst = std::max({worst, std::abs(c - std::cos(x)), std::abs(s - std::sin(x))});
  }
  EXPECT_LT(worst, 4e-19L) << static_cast<double>(worst);  // measured: 1.08e-19, one ulp
}

// The fused pass's block epilogue (mode_sums.hpp lane_sums8): lane i of the result is v[i]'s lane
// sum, bit for bit in the stated order ((x0 + x4) + (x2 + x6)) + ((x1 + x5) + (x3 + x7)).
TEST(FastPath, LaneSumsOfEightVectorsAddInTheirFixedOrder) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    std::array<Vec8, 8> v;
    for (auto& x : v)
      for (int k = 0; k < 8; ++k) x[k] = value(rng) * std::ldexp(1.0, trial % 40 - 20);
    Vec8 sums;
    lane_sums8<Vec8>(v, sums);
    for (int i = 0; i < 8; ++i) {
      const Vec8 x = v[i];
      const double expected = ((x[0] + x[4]) + (x[2] + x[6])) + ((x[1] + x[5]) + (x[3] + x[7]));
      EXPECT_EQ(sums[i], expected) << "trial " << trial << " lane " << i;
    }
  }
}
