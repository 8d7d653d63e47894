// One observer concept for every solver (observer.hpp): each solver calls on_start first,
// on_impact once per impact in order (numbered 1..f, at the result's times and speeds),
// on_flight once per flight (normal-mode solvers), on_sample on its grid (MD), on_finish last;
// and the state it shows is the solver's own (energies add up, MD's particles are where MD says).
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <string>
#include <vector>

#include "restitution/hard_wall.hpp"
#include "restitution/md.hpp"
#include "restitution/observer.hpp"
#include "restitution/soft_wall.hpp"
#include "support.hpp"

using namespace restitution;
using restitution::testing::near_relative;

namespace {

struct Log : Observer {
  explicit Log(double interval = 0) : interval_(interval) {}
  std::string calls;  // S start, I impact, F flight, M sample, E end
  std::vector<ImpactEvent> impacts;
  std::vector<double> energies;  // total energy seen at each impact (modal solvers)
  std::vector<double> sample_times;
  std::size_t finish_size = 0;
  double interval_;

  void on_start(const State&) override { calls += 'S'; }
  void on_impact(const ImpactEvent& e, const State& s) override {
    calls += 'I';
    impacts.push_back(e);
    if (!s.omega().empty()) {
      double sum = 0;
      for (std::size_t j = 0; j < s.size(); ++j) sum += s.mode_energy(j);
      energies.push_back(sum);
    }
  }
  void on_flight(const State&, double, double) override { calls += 'F'; }
  double sample_interval() const override { return interval_; }
  void on_sample(const State& s) override {
    calls += 'M';
    sample_times.push_back(s.time());
    EXPECT_EQ(s.positions().size(), s.size());
  }
  void on_finish(const State& s) override {
    calls += 'E';
    finish_size = s.size();
  }
};

void expect_events_match(const Log& log, const std::vector<double>& times,
                         const std::vector<double>& speeds) {
  ASSERT_EQ(log.impacts.size(), times.size());
  for (std::size_t p = 0; p < times.size(); ++p) {
    EXPECT_EQ(log.impacts[p].p, p + 1);
    EXPECT_EQ(log.impacts[p].time, times[p]);
    EXPECT_EQ(log.impacts[p].speed, speeds[p]);
  }
}

}  // namespace

TEST(Observer, HardWallCallsInOrder) {
  const Chain c = cushioned(33, 0.2);
  Log log;
  const HardWallResult r = hard_wall(c, spectrum(c), {}, &log);
  std::string expected = "S";
  for (std::size_t p = 0; p < r.collisions; ++p) expected += "IF";
  EXPECT_EQ(log.calls, expected + "E");
  expect_events_match(log, r.impact_times, r.impact_speeds);
  for (double e : log.energies) EXPECT_TRUE(near_relative(e, 33 / 2.0, 1e-13));
  EXPECT_EQ(log.finish_size, 33u);
}

// An observer reads the state but never changes the answer.
TEST(Observer, DoesNotChangeTheResult) {
  const Chain c = random_chain(200, 5);
  const Spectrum s = spectrum(c);
  Log log;
  const HardWallResult with = hard_wall(c, s, {}, &log), without = hard_wall(c, s);
  EXPECT_EQ(with.eta, without.eta);
  EXPECT_EQ(with.impact_times, without.impact_times);
}

TEST(Observer, SoftWallCallsAtContactStarts) {
  const Chain c = homogeneous(20);
  SoftWallOptions o;
  o.zeta = 30.0;
  Log log;
  const SoftWallResult r = soft_wall(c, spectrum(c), o, &log);
  std::string expected = "S";
  expected.append(r.collisions, 'I');
  EXPECT_EQ(log.calls, expected + "E");
  expect_events_match(log, r.impact_times, r.impact_speeds);
}

TEST(Observer, MdSamplesOnItsGrid) {
  const Chain c = homogeneous(9, 8.0);
  MdOptions o;
  o.dt = 1e-3;
  Log log(0.25);  // every 250 steps
  const MdResult r = md(c, o, &log);
  EXPECT_EQ(log.calls.front(), 'S');
  EXPECT_EQ(log.calls.back(), 'E');
  EXPECT_EQ(std::count(log.calls.begin(), log.calls.end(), 'I'), static_cast<long>(r.collisions));
  expect_events_match(log, r.impact_times, r.impact_speeds);
  ASSERT_GE(log.sample_times.size(), 2u);
  EXPECT_EQ(log.sample_times[0], 0.0);
  EXPECT_EQ(log.sample_times.size(), r.steps / 250 + 1);
}
