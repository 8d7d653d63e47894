// The hard-wall engine against closed forms, the paper's numbers, conservation laws and an
// extended-precision run of the same mapping.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <numeric>

#include "restitution/hard_wall.hpp"
#include "restitution/observers.hpp"
#include "support.hpp"

using namespace restitution;
using restitution::testing::near_absolute;
using restitution::testing::near_relative;

namespace {
HardWallResult run(const Chain& c, double velocity = 1.0) {
  HardWallOptions o;
  o.velocity = velocity;
  return run_hard_wall(c, spectrum(c), o);
}
}  // namespace

// n = 2 (numerics.md): one internal mode omega = sqrt(2k); eta = 1 exactly, f = 2, dt =
// pi/sqrt(2k).
TEST(HardWall, TwoParticlesClosedForm) {
  for (double k : {1.0, 3.7, 0.01}) {
    const HardWallResult r = run(homogeneous(2, k));
    EXPECT_EQ(r.collisions, 2u) << k;
    EXPECT_TRUE(near_absolute(r.eta, 1.0, 1e-13)) << k;
    EXPECT_TRUE(near_relative(r.contact_time, std::numbers::pi / std::sqrt(2 * k), 1e-13)) << k;
    EXPECT_EQ(r.stop_reason, StopReason::receded);
  }
}

// Dimensional analysis (paper Sec. III): eta of the homogeneous chain depends on n only; times
// scale as sqrt(m/k) and do not depend on v_c.
TEST(HardWall, HomogeneousEtaIndependentOfSpringAndSpeed) {
  const HardWallResult base = run(homogeneous(50, 1.0));
  for (auto [k, v] : {std::pair{7.3, 1.0}, std::pair{1.0, 0.37}, std::pair{0.2, 5.0}}) {
    const HardWallResult r = run(homogeneous(50, k), v);
    EXPECT_EQ(r.collisions, base.collisions);
    EXPECT_TRUE(near_relative(r.eta, base.eta, 1e-13)) << "k=" << k << " v=" << v;
    EXPECT_TRUE(near_relative(r.contact_time * std::sqrt(k), base.contact_time, 1e-12));
    EXPECT_TRUE(near_relative(r.lambda, base.lambda, 1e-12));
    EXPECT_TRUE(near_relative(r.kappa, base.kappa, 1e-12));
  }
}

TEST(HardWall, PaperCollisionCounts) {
  EXPECT_EQ(run(homogeneous(9, 8.0)).collisions, 8u);  // Fig. 4: p = 0 .. f = 8
  EXPECT_EQ(run(cushioned(33, 0.2)).collisions, 24u);  // Fig. 9: p = 1 .. 24
}

// Paper Sec. III: lambda = 2.2995, kappa = 1.1498 (n -> infinity), f ~ 0.8697 n, T ~ 2n sqrt(m/k).
// Measured: n = 200 gives lambda = 2.299551, kappa = 1.149766; n = 1000 and 10^4 give 2.299541,
// 1.149770. So 4 significant digits at n = 200, and the paper's 4 decimals by n = 1000.
TEST(HardWall, HomogeneousPlateauAtN200) {
  const HardWallResult r = run(homogeneous(200, 1.0));
  EXPECT_TRUE(near_absolute(r.lambda, 2.2995, 1e-4));
  EXPECT_TRUE(near_absolute(r.kappa, 1.1498, 1e-4));
  EXPECT_TRUE(near_absolute(static_cast<double>(r.collisions) / 200.0, 0.87, 0.01));
  EXPECT_TRUE(near_absolute(r.contact_time / 200.0, 2.0, 0.01));
  EXPECT_TRUE(near_absolute(r.lambda / r.kappa, 2.0, 1e-3));  // impulse argument, paper Eq. 16
  const HardWallResult large = run(homogeneous(1000, 1.0));
  EXPECT_TRUE(near_absolute(large.lambda, 2.2995, 5e-5));
  EXPECT_TRUE(near_absolute(large.kappa, 1.1498, 5e-5));
}

TEST(HardWall, EnergyConserved) {
  for (const Chain& c : {homogeneous(1000, 1.0), cushioned(101, 0.1),
                         random_chain(300, 4, 0.5, 0.5), random_chain(64, 9, 0.9, 0.9)}) {
    const HardWallResult r = run(c);
    EXPECT_LT(r.energy_error, 1e-12) << c.name;
    EXPECT_EQ(r.stop_reason, StopReason::receded) << c.name;
  }
}

// Impulse balance M (V_after + v_c) = sum_p 2 m_1 v_p, with V_after taken from the energy left
// in the internal modes (independent of how the engine accumulates V).
TEST(HardWall, ImpulseBalance) {
  for (const Chain& c :
       {homogeneous(300, 2.0), cushioned(33, 0.2), random_chain(80, 2, 0.7, 0.6)}) {
    FinalModeRecorder final_modes;
    const double velocity = 0.8;
    HardWallOptions o;
    o.velocity = velocity;
    const HardWallResult r = run_hard_wall(c, spectrum(c), o, final_modes);
    const double mass = c.total_mass();
    const double e0 = mass * velocity * velocity / 2;
    const double internal =
        std::accumulate(final_modes.energies().begin() + 1, final_modes.energies().end(), 0.0);
    const double v_after = std::sqrt(2 * (e0 - internal) / mass);
    double impulse = 0;
    for (double v : r.impact_speeds) impulse += 2 * c.masses[0] * v;
    EXPECT_TRUE(near_relative(mass * (v_after + velocity), impulse, 1e-12)) << c.name;
    EXPECT_TRUE(near_relative(r.cm_velocity, v_after, 1e-12)) << c.name;
    EXPECT_TRUE(near_relative(r.eta, (v_after / velocity) * (v_after / velocity), 1e-12)) << c.name;
  }
}

// The same mapping carried entirely in long double (64-bit mantissa, reference search): the
// double engine's eta must agree to ~13 digits. Measured at n = 1000 (CLI build, seven velocities
// 0.45 .. 3.1, which leave eta unchanged): the fast path 0.4 .. 1.6e-13 above the long-double
// run, before and after the fused kick-and-model pass (which moved velocity 1 from 5e-14 to
// 1.6e-13, this test's build 1.7e-13), hence 3e-13 there; n = 9, 33, 201 agree to ~1e-15. The
// contact time (last impact minus first) of cushioned(201, 0.2), 156 impacts, is the most
// sensitive figure here: double vs long double measured 3.4e-14 .. 2.6e-13 relative with the
// spectra of the two general solvers and the two builds (library, test), so it gets 1e-12.
TEST(HardWall, AgreesWithExtendedPrecisionRun) {
  for (const Chain& c :
       {homogeneous(9, 8.0), homogeneous(1000, 1.0), cushioned(33, 0.2), cushioned(201, 0.2)}) {
    const Spectrum s = spectrum(c);
    HardWallOptions reference;
    reference.fast_path = false;
    const HardWallResult d = run_hard_wall<double>(c, s), ld = run_hard_wall<long double>(c, s, reference);
    EXPECT_EQ(d.collisions, ld.collisions) << c.name;
    EXPECT_TRUE(near_absolute(d.eta, ld.eta, c.size() >= 1000 ? 3e-13 : 1e-13)) << c.name;
    EXPECT_TRUE(near_relative(d.contact_time, ld.contact_time, 1e-12)) << c.name;
  }
}

// Without the long-double head the eta error grows like eps n^1.4 (measured 4.4e-13 at n = 1000,
// 6e-12 at 10^4): the reason the head exists. This guards against it silently doing nothing.
TEST(HardWall, ExtendedHeadMattersAtLargeN) {
  const Chain c = homogeneous(1000, 1.0);
  const Spectrum s = spectrum(c);
  HardWallOptions reference;
  reference.fast_path = false;
  const double truth = run_hard_wall<long double>(c, s, reference).eta;
  HardWallOptions no_head = reference, head = reference;
  no_head.extended_modes = 0;
  head.extended_modes = 16;
  const double plain = run_hard_wall<double>(c, s, no_head).eta;
  const double headed = run_hard_wall<double>(c, s, head).eta;
  EXPECT_LT(std::abs(headed - truth), 0.2 * std::abs(plain - truth))
      << "headed " << headed << " plain " << plain << " reference " << truth;
}

// The head grows as n / 128 (8 to 2048 modes) and is carried in whole SIMD vectors, so that the
// tail's pass starts on a vector boundary (at n = 10^5 a head of 781 modes cost 3.4 s, 768 1.4 s):
// asking for 13 modes gives 16, bit for bit.
TEST(HardWall, HeadGrowsWithNInWholeVectors) {
  EXPECT_EQ(ModalState<double>::default_extended_modes(255), 0u);
  EXPECT_EQ(ModalState<double>::default_extended_modes(1000), 8u);
  EXPECT_EQ(ModalState<double>::default_extended_modes(100000), 781u);
  EXPECT_EQ(ModalState<double>::default_extended_modes(10000000), 2048u);
  const Chain c = homogeneous(600, 1.0);
  const Spectrum s = spectrum(c);
  HardWallOptions thirteen, sixteen;
  thirteen.extended_modes = 13;
  sixteen.extended_modes = 16;
  EXPECT_EQ(run_hard_wall(c, s, thirteen).eta, run_hard_wall(c, s, sixteen).eta);
}

// The two spectra themselves move eta by 8.2e-13 at n = 500 (the long-double runs on them:
// 0.9882931119851841 and 0.9882931119843661); the double runs add rounding-level noise of a few
// 1e-13 (this test's build: 1.04e-12 apart, the CLI's 8.2e-13), hence 2e-12.
TEST(HardWall, GeneralSpectrumGivesTheSameEta) {
  const Chain c = homogeneous(500, 1.0);
  const HardWallResult a = run_hard_wall(c, closed_form_spectrum(c));
  const HardWallResult b = run_hard_wall(c, general_spectrum(c));
  EXPECT_EQ(a.collisions, b.collisions);
  EXPECT_TRUE(near_absolute(a.eta, b.eta, 2e-12));
}

TEST(HardWall, DeterministicRunToRun) {
  const Chain c = random_chain(500, 3, 0.5, 0.2);
  const Spectrum s = spectrum(c);
  const HardWallResult a = run_hard_wall(c, s), b = run_hard_wall(c, s);
  EXPECT_EQ(a.eta, b.eta);  // bit-identical
  EXPECT_EQ(a.impact_times, b.impact_times);
}

TEST(HardWall, StopsAtMaxImpactsAndSaysSo) {
  HardWallOptions o;
  o.max_impacts = 5;
  const Chain c = homogeneous(100);
  const HardWallResult r = run_hard_wall(c, spectrum(c), o);
  EXPECT_EQ(r.collisions, 5u);
  EXPECT_EQ(r.stop_reason, StopReason::max_impacts);
  EXPECT_STREQ(to_string(r.stop_reason), "max_impacts");
}

TEST(HardWall, CushionedChainLosesEnergyHomogeneousDoesNot) {
  // Paper Secs. III-IV: 1 - eta falls with n for the homogeneous chain; the cushion keeps eta
  // well below 1 (Fig. 7).
  EXPECT_GT(run(homogeneous(400)).eta, run(homogeneous(50)).eta);
  EXPECT_LT(run(cushioned(401, 0.2)).eta, 0.9);
}
