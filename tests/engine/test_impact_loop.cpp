// The loop control every engine shares (impact_loop.hpp): a checkpoint at once and then after
// each interval, one question to the observer per interrupted(), a save before an interrupt's
// stop, the cap, the search's two endings, and the default impact cap.
#include <gtest/gtest.h>

#include "engine/impact_loop.hpp"
#include "restitution/chain.hpp"

using namespace restitution;
using engine::ImpactLoop;

namespace {

struct Still final : State {
  double time() const noexcept override { return 0; }
  std::size_t size() const noexcept override { return 1; }
  double cm_position() const noexcept override { return 0; }
  double cm_velocity() const noexcept override { return 0; }
  double internal_energy() const noexcept override { return 0; }
};

// Goes on `left` times, then asks to stop; counts the questions.
struct StopAfter : Observer {
  explicit StopAfter(int n) : left(n) {}
  int left, asked = 0;
  bool keep_going(const State&) override {
    ++asked;
    return left-- > 0;
  }
};

}  // namespace

TEST(ImpactLoop, CheckpointsAtOnceThenAfterEachInterval) {
  int saves = 0;
  ImpactLoop loop(
      nullptr, ImpactLoop::no_cap, [&] { ++saves; }, 3600.0);
  EXPECT_TRUE(loop.checkpointing());
  loop.checkpoint_if_due();
  EXPECT_EQ(saves, 1);  // the first at once
  loop.checkpoint_if_due();
  EXPECT_EQ(saves, 1);  // not again within the hour
  ImpactLoop often(
      nullptr, ImpactLoop::no_cap, [&] { ++saves; }, 0.0);
  often.checkpoint_if_due();
  often.checkpoint_if_due();
  EXPECT_EQ(saves, 3);
  ImpactLoop none(nullptr);
  EXPECT_FALSE(none.checkpointing());
  none.checkpoint_if_due();
  EXPECT_EQ(saves, 3);
}

TEST(ImpactLoop, AnInterruptAsksOnceAndSavesBeforeItStops) {
  const Still view;
  StopAfter observer(2);
  int saves = 0;
  ImpactLoop loop(&observer, ImpactLoop::no_cap, [&] { ++saves; });
  EXPECT_FALSE(loop.interrupted(view));
  EXPECT_FALSE(loop.interrupted(view));
  EXPECT_FALSE(loop.stopped());
  EXPECT_TRUE(loop.interrupted(view));
  EXPECT_EQ(observer.asked, 3);
  EXPECT_EQ(saves, 1);
  EXPECT_EQ(loop.reason(), StopReason::interrupted);
  ImpactLoop alone(nullptr);  // no observer: never interrupted
  EXPECT_FALSE(alone.interrupted(view));
}

TEST(ImpactLoop, CapAndSearchEndingsNameTheirReasons) {
  ImpactLoop capped(nullptr, 5);
  EXPECT_FALSE(capped.capped(4));
  EXPECT_TRUE(capped.capped(5));
  EXPECT_EQ(capped.reason(), StopReason::max_impacts);
  ImpactLoop found(nullptr);
  EXPECT_FALSE(found.search_ended(true, false));
  EXPECT_TRUE(found.search_ended(false, true));
  EXPECT_EQ(found.reason(), StopReason::receded);
  ImpactLoop horizon(nullptr);
  EXPECT_TRUE(horizon.search_ended(false, false));
  EXPECT_EQ(horizon.reason(), StopReason::horizon);
  ImpactLoop own(nullptr);
  EXPECT_TRUE(own.stop(StopReason::unstable));
  EXPECT_EQ(own.reason(), StopReason::unstable);
}

TEST(ImpactLoop, DefaultCapIsHardWallsDefault) {
  // 100 (n + M / m_1) + 1000: n = 10 homogeneous is 100 * 20 + 1000.
  EXPECT_EQ(engine::default_impact_cap(homogeneous(10)), 3000u);
}
