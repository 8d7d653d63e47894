// Recorders, and the strongest check of the root search: a dense independent scan of x_1(t)
// over every flight, on hundreds of chains, never finds particle 1 behind the wall.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numeric>

#include "restitution/hard_wall.hpp"
#include "restitution/recorders.hpp"
#include "support.hpp"

using namespace restitution;
using restitution::testing::near_absolute;
using restitution::testing::near_relative;

namespace {

// x_1(tau) from the state's amplitudes, summed here in long double, independently of mode_sums.
struct WallScan : Observer {
  const Spectrum* spectrum = nullptr;
  double first_mass = 1;
  double min_x1 = 1e300;
  std::size_t flights = 0;

  WallScan(const Spectrum* s, double m1) : spectrum(s), first_mass(m1) {}

  long double x1(const State& s, long double tau) const {
    long double y = s.cm_position() + s.cm_velocity() * tau;
    for (std::size_t j = 1; j < s.size(); ++j) {
      const long double w = s.omega()[j];
      const std::complex<double> c = s.amplitude(j);
      y += spectrum->g[j] / std::sqrt(first_mass) *
           (c.real() * std::cos(w * tau) + c.imag() * std::sin(w * tau)) / w;
    }
    return y;
  }

  void on_flight(const State& s, double t_begin, double t_end) override {
    ++flights;
    double span = t_end - t_begin;
    if (!std::isfinite(span)) {
      // After the last impact: scan up to the proof's horizon (R - Y) / V.
      long double reach = 0;
      for (std::size_t j = 1; j < s.size(); ++j) {
        reach += spectrum->g[j] / std::sqrt(first_mass) * std::abs(s.amplitude(j)) / s.omega()[j];
      }
      span = static_cast<double>(std::max(0.0L, (reach - s.cm_position()) / s.cm_velocity()));
    }
    const double h = 0.02 / spectrum->omega.back();
    const double skip = std::min(span * 1e-6, h);  // the impact points themselves are at 0
    for (double tau = skip; tau < span - skip; tau += h) {
      const long double a = x1(s, tau), b = x1(s, std::min(tau + h, span - skip));
      double lo = tau, hi = std::min(tau + h, span - skip);
      // Refine any sample pair that comes close to the wall by golden-section on the minimum.
      if (std::min(a, b) < 1e-3L) {
        for (int it = 0; it < 60; ++it) {
          const double m1 = lo + 0.382 * (hi - lo), m2 = lo + 0.618 * (hi - lo);
          (x1(s, m1) < x1(s, m2) ? hi : lo) = (x1(s, m1) < x1(s, m2) ? m2 : m1);
        }
        min_x1 = std::min(min_x1, static_cast<double>(x1(s, (lo + hi) / 2)));
      }
      min_x1 = std::min(min_x1, static_cast<double>(std::min(a, b)));
    }
  }
};

}  // namespace

TEST(Recorders, NoMissedImpactOnRandomChains) {
  int chains = 0;
  for (std::uint64_t seed = 1; chains < 220; ++seed) {
    const std::size_t n = 3 + seed % 28;
    const Chain c = seed % 5 == 0 ? cushioned(n, 0.05 + 0.19 * static_cast<double>(seed % 5))
                                  : random_chain(n, seed, 0.9 * static_cast<double>(seed % 7) / 7.0,
                                                 0.8 * static_cast<double>(seed % 3) / 3.0);
    const Spectrum s = spectrum(c);
    WallScan scan{&s, c.masses.front()};
    const HardWallResult r = hard_wall(c, s, {}, &scan);
    ASSERT_EQ(r.stop_reason, StopReason::receded) << c.name;
    EXPECT_EQ(scan.flights, r.collisions);
    EXPECT_GT(scan.min_x1, -1e-12) << c.name << ": particle 1 found behind the wall";
    ++chains;
  }
  EXPECT_GE(chains, 200);
}

TEST(Recorders, ModeEnergiesAddUpAndFollowThePaper) {
  const Chain c = homogeneous(9, 8.0);
  ModeEnergyRecorder rec(std::vector<std::size_t>{0, 1, 2, 3, 4, 5, 6, 7, 8});
  const HardWallResult r = hard_wall(c, spectrum(c), {}, &rec);
  ASSERT_EQ(rec.energies().size(), r.collisions + 1);  // p = 0 .. f
  const double e0 = 9.0 / 2;
  EXPECT_TRUE(near_relative(rec.energies()[0][0], e0, 1e-15));
  for (const auto& row : rec.energies()) {
    EXPECT_TRUE(near_relative(std::accumulate(row.begin(), row.end(), 0.0), e0, 1e-13));
  }
  EXPECT_TRUE(near_relative(rec.energies().back()[0], r.eta * e0, 1e-13));
  // Paper Fig. 4(a): E_2 takes the c.m. energy during 0 <= p <= 4 and gives it back by p = 8.
  std::vector<double> e2;
  for (const auto& row : rec.energies()) e2.push_back(row[1]);
  const auto peak = std::max_element(e2.begin(), e2.end()) - e2.begin();
  EXPECT_GE(peak, 3);
  EXPECT_LE(peak, 5);
  EXPECT_LT(e2.back(), 0.1 * e2[peak]);
}

TEST(Recorders, FinalModesAndTrajectory) {
  const Chain c = cushioned(33, 0.2);
  FinalModeRecorder final_modes;
  TrajectoryRecorder trajectory(c, 0.01);
  ObserverList set{&final_modes, &trajectory};
  const HardWallResult r = hard_wall(c, spectrum(c), {}, &set);
  const auto& e = final_modes.energies();
  EXPECT_TRUE(near_relative(e[0], r.eta * 33 / 2.0, 1e-13));
  // Paper Fig. 11: E_2^(f) is the largest trapped energy.
  EXPECT_EQ(std::max_element(e.begin() + 1, e.end()) - e.begin(), 1);
  const Trajectory& traj = trajectory.trajectory();
  ASSERT_GT(static_cast<double>(traj.times.size()), r.contact_time / 0.01);
  for (std::size_t i = 0; i < c.size(); ++i)
    EXPECT_NEAR(traj.positions[0][i], static_cast<double>(i), 1e-12);
  for (const auto& x : traj.positions) EXPECT_GT(x[0], -1e-10);  // particle 1 never behind the wall
  // After the interaction the c.m. moves at V_after.
  const auto& last = traj.positions.back();
  const auto& before = traj.positions[traj.positions.size() - 2];
  const double cm_last = std::accumulate(last.begin(), last.end(), 0.0) / 33.0;
  const double cm_before = std::accumulate(before.begin(), before.end(), 0.0) / 33.0;
  EXPECT_TRUE(near_relative((cm_last - cm_before) / 0.01, r.cm_velocity, 1e-9));
}
