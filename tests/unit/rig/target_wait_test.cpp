// The table while the tracker is unsure of the target or has lost it: the hold and the sweep on
// their own, and in the simulated rig's loop with a tracker that doubts for five seconds: the
// table keeps to its hold or its sweep, and follows the box again once it is trusted.
#include "rig/target_wait.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "rig/rig_loop.h"
#include "tests/unit/rig/rig_bench.h"

namespace rgbt::app {

using namespace rig;
namespace {

TEST(TargetWait, HoldingCommandsRest) {
  TargetWait wait({OnLost::hold, 10.0, 30.0}, drivers::TurntableMechanics{}, 0.0);
  wait.saw_target(20.0);
  EXPECT_EQ(wait.rate(25.0), 0.0);
}

TEST(TargetWait, ASweepTurnsBackAtTheEndsOfItsSpanRoundTheLastBearing) {
  TargetWait wait({OnLost::sweep, 10.0, 30.0}, drivers::TurntableMechanics{}, 0.0);
  wait.saw_target(20.0);
  EXPECT_DOUBLE_EQ(wait.low_deg(), 5.0);
  EXPECT_DOUBLE_EQ(wait.high_deg(), 35.0);
  EXPECT_GT(wait.rate(20.0), 0.0);
  EXPECT_LT(wait.rate(35.0), 0.0);  // at the top: back down
  EXPECT_LT(wait.rate(20.0), 0.0);  // and it keeps going down…
  EXPECT_GT(wait.rate(5.0), 0.0);   // …until the bottom
}

TEST(TargetWait, ASweepStaysInsideTheSoftLimits) {
  drivers::TurntableMechanics m;
  m.soft_max_deg = 30.0;
  TargetWait wait({OnLost::sweep, 10.0, 30.0}, m, 0.0);
  wait.saw_target(25.0);
  EXPECT_DOUBLE_EQ(wait.high_deg(), 30.0);
  EXPECT_DOUBLE_EQ(wait.low_deg(), 0.0);
}

// A tracker whose box sits still and that says it is unsure from `doubt_from` (an update count)
// for `doubt_for` updates: what the loop does with a box it may not trust, whatever the tracker.
class DoubtingTracker final : public Tracker {
 public:
  DoubtingTracker(int doubt_from, int doubt_for)
      : from_(doubt_from), until_(doubt_from + doubt_for) {}
  Modalities uses() const override { return {true, true}; }
  void init(const FrameSet&, const Box& box) override {
    box_ = box;
    updates_ = 0;
  }
  TrackResult update(const FrameSet& frames) override {
    ++updates_;
    const bool unsure = updates_ >= from_ && updates_ < until_;
    // Off to the right of the centre: a servo that believed it would turn the table.
    const Box box{frames.visible.cols * 0.75, box_.y, box_.w, box_.h};
    return {box, unsure ? 0.1 : 1.0, unsure ? TrackState::lost : TrackState::tracking};
  }

 private:
  int from_;
  int until_;
  int updates_ = 0;
  Box box_;
};

// The table's angles over the cycles the tracker doubted, once the wait has begun.
std::pair<double, double> table_while_unsure(OnLost on_lost, std::vector<CycleRecord>& records) {
  RigLoopConfig config;
  config.wait.on_lost = on_lost;
  Bench b(Bench::small(), config);
  DoubtingTracker doubting(30, 150);
  b.loop = std::make_unique<RigLoop>(b.sim.simulator(), b.visible, b.thermal, doubting,
                                     b.sim.table(), b.servo, config);
  b.loop->pump_cameras_in_loop(true);
  records = b.cycles(220);
  double low = 1e9;
  double high = -1e9;
  // Record 0 is the tracker's start, record k its k-th update: 30..179 are unsure. The table
  // has braked from the servo's rate a third of a second in.
  for (std::size_t i = 30; i < 180; ++i) {
    EXPECT_NE(records[i].state, TrackState::tracking) << i;
    if (i < 40) continue;
    low = std::min(low, records[i].table_deg);
    high = std::max(high, records[i].table_deg);
  }
  return {low, high};
}

TEST(TargetWaitLoop, WhileTheTrackerIsUnsureTheTableHoldsAndThenFollowsAgain) {
  std::vector<CycleRecord> records;
  const auto [low, high] = table_while_unsure(OnLost::hold, records);
  EXPECT_LT(high - low, 0.05) << "the table moved while it held";
  // Before the doubt and after it the servo chases the box off to the right.
  EXPECT_GT(records[29].table_deg, records[5].table_deg + 0.5);
  EXPECT_GT(records[219].table_deg, records[185].table_deg + 0.5);
}

TEST(TargetWaitLoop, WhileTheTrackerIsUnsureTheTableSweepsItsSpan) {
  std::vector<CycleRecord> records;
  const auto [low, high] = table_while_unsure(OnLost::sweep, records);
  const double span = TargetWaitConfig{}.sweep_span_deg;
  // In five seconds at 10°/s it reaches both ends, and never goes beyond them (they allow for
  // braking).
  EXPECT_GT(high - low, span - 1.0);
  EXPECT_LE(high - low, span);
}

}  // namespace
}  // namespace rgbt::app
