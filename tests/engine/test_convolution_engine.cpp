// The convolution engine (hard_wall() with HardWallEngine::convolution) against the normal-mode
// engine: the same impacts, eta and final modes; its energy balance (the internal energy from
// the final modes against energy conservation); determinism; the automatic choice.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "restitution/hard_wall.hpp"
#include "restitution/recorders.hpp"
#include "restitution/threads.hpp"

namespace restitution {
namespace {

HardWallResult run(const Chain& chain, const Spectrum& s, HardWallEngine engine,
                   Observer* observer = nullptr, double velocity = 1.0) {
  HardWallOptions o;
  o.engine = engine;
  o.velocity = velocity;
  return hard_wall(chain, s, o, observer);
}

// The engine's accuracy targets: eta to 1e-10, the same impacts; speeds and times to 1e-8 (the
// engines' rounding differs: the convolution's sums grow with sum_q J_q, docs/accuracy.md).
void expect_same_collision(const Chain& chain, double eta_tolerance) {
  const Spectrum s = spectrum(chain);
  const HardWallResult modes = run(chain, s, HardWallEngine::modes);
  const HardWallResult conv = run(chain, s, HardWallEngine::convolution);
  ASSERT_EQ(conv.stop_reason, StopReason::receded) << chain.name;
  ASSERT_EQ(conv.collisions, modes.collisions) << chain.name;
  EXPECT_NEAR(conv.eta, modes.eta, eta_tolerance) << chain.name;
  EXPECT_LT(conv.energy_error, 1e-11) << chain.name;
  EXPECT_EQ(conv.grazes, modes.grazes) << chain.name;
  for (std::size_t p = 0; p < modes.collisions; ++p) {
    EXPECT_NEAR(conv.impact_times[p], modes.impact_times[p], 1e-8 * (1 + modes.impact_times[p]))
        << chain.name << " impact " << p;
    EXPECT_NEAR(conv.impact_speeds[p], modes.impact_speeds[p], 1e-8) << chain.name << " " << p;
  }
}

TEST(ConvolutionEngine, SameCollisionsAsTheModesEngineOnHomogeneousChains) {
  for (std::size_t n = 2; n <= 40; ++n) expect_same_collision(homogeneous(n), 1e-12);
  for (const std::size_t n : {64u, 100u, 257u, 1000u}) expect_same_collision(homogeneous(n), 1e-11);
  expect_same_collision(homogeneous(300, 7.5), 1e-11);
}

TEST(ConvolutionEngine, SameCollisionsOnCushionedAndRandomChains) {
  // Non-chaotic cases (the modes engine's double and long double runs agree to ~1e-13 there);
  // docs/accuracy.md measures the engines on larger and on chaotic ones.
  expect_same_collision(cushioned(101, 0.5), 1e-10);
  expect_same_collision(cushioned(301, 0.3), 1e-10);
  expect_same_collision(random_chain(300, 1), 1e-10);
  expect_same_collision(random_chain(200, 5, 0.3, 0.3), 1e-10);
}

TEST(ConvolutionEngine, HeldBackLongDoubleEtaAtTenThousand) {
  // The modes engine's long-double eta at n = 10^4 (tests/engine/test_modal_state.cpp).
  const Chain c = homogeneous(10000);
  const HardWallResult r = run(c, spectrum(c), HardWallEngine::convolution);
  EXPECT_NEAR(r.eta, 0.9986125376603687, 1e-11);
  EXPECT_EQ(r.collisions, 8697u);
  EXPECT_LT(r.energy_error, 1e-11);
}

TEST(ConvolutionEngine, FinalModesAreTheModesEnginesAndHoldTheLostEnergy) {
  for (const Chain& chain :
       {homogeneous(200), cushioned(301, 0.3), random_chain(120, 2, 0.4, 0.2)}) {
    const Spectrum s = spectrum(chain);
    FinalModeRecorder a, b;
    const HardWallResult modes = run(chain, s, HardWallEngine::modes, &a);
    const HardWallResult conv = run(chain, s, HardWallEngine::convolution, &b);
    ASSERT_EQ(b.energies().size(), chain.size());
    EXPECT_EQ(b.omega(), s.omega);
    const double e0 = 0.5 * chain.total_mass();
    for (std::size_t j = 0; j < chain.size(); ++j) {
      EXPECT_NEAR(b.energies()[j], a.energies()[j], 1e-10 * e0) << chain.name << " mode " << j;
    }
    EXPECT_NEAR(conv.inelasticity, modes.inelasticity, 1e-10) << chain.name;
  }
}

TEST(ConvolutionEngine, SpeedScalesOutAndResultsAreDeterministic) {
  const Chain chain = homogeneous(500, 2.0);
  const Spectrum s = spectrum(chain);
  const HardWallResult one = run(chain, s, HardWallEngine::convolution, nullptr, 1.0);
  const HardWallResult fast = run(chain, s, HardWallEngine::convolution, nullptr, 250.0);
  EXPECT_EQ(one.collisions, fast.collisions);
  EXPECT_NEAR(one.eta, fast.eta, 1e-12);
  set_max_threads(1);
  const HardWallResult single = run(chain, s, HardWallEngine::convolution);
  set_max_threads(2);
  const HardWallResult two = run(chain, s, HardWallEngine::convolution);
  set_max_threads(0);
  EXPECT_EQ(single.eta, one.eta);
  EXPECT_EQ(two.eta, one.eta);
  EXPECT_EQ(two.impact_times, one.impact_times);
  EXPECT_EQ(two.impact_speeds, one.impact_speeds);
}

TEST(ConvolutionEngine, AutomaticChoosesItFromTheCrossover) {
  const Chain small = homogeneous(convolution_crossover - 1),
              large = homogeneous(convolution_crossover);
  const HardWallResult a = run(small, spectrum(small), HardWallEngine::automatic);
  const HardWallResult b = run(large, spectrum(large), HardWallEngine::automatic);
  // The modes engine counts passes over all modes; the convolution engine only evaluations.
  EXPECT_GT(a.passes, 0u);
  const HardWallResult bm = run(large, spectrum(large), HardWallEngine::convolution);
  EXPECT_EQ(b.eta, bm.eta);
  EXPECT_EQ(b.impact_times, bm.impact_times);
}

}  // namespace
}  // namespace restitution
