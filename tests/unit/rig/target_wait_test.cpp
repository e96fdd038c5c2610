// The table while the tracker is unsure of the target or has lost it: the hold and the sweep on
// their own; in the simulated rig's loop with a tracker that doubts for five seconds, the table
// keeps to its hold or its sweep and follows the box again once it is trusted; and SGT in the loop
// on the leaves scene, where the walker goes behind a wall and out of view and comes back.
#include "rig/target_wait.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "rig/rig_loop.h"
#include "rig/rig_pipeline.h"
#include "tests/unit/rig/rig_bench.h"
#include "tracker/track_state.h"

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

TEST(TargetWait, ASweepStartsTheWayTheTargetWasGoing) {
  TargetWait wait({OnLost::sweep, 10.0, 30.0}, drivers::TurntableMechanics{}, 0.0);
  wait.saw_target(21.0);
  wait.saw_target(20.0);
  EXPECT_LT(wait.rate(20.0), 0.0);
  wait.saw_target(20.5);
  EXPECT_GT(wait.rate(20.5), 0.0);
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

// SGT in the simulated rig's loop on the leaves scene (docs/rig.md), assembled as `rgbt-rig run`
// assembles it, 20 s from power-on at the default 640 × 480.
std::vector<CycleRecord> leaves_with_sgt(OnLost on_lost) {
  RigConfig config = default_rig_config();
  config.sim.scenario = SimScenario::leaves;
  config.loop.wait.on_lost = on_lost;
  rt::VirtualClock clock(1'000'000'000);
  SimulatedRig sim(clock, config);
  const StartupCheck check;
  RigPipeline pipeline(sim, config, config.loop, &check);
  std::vector<CycleRecord> records;
  LoopRun run;
  run.virtual_clock = true;
  run.cycles = 600;
  run.on_record = [&records](const CycleRecord& r) { records.push_back(r); };
  pipeline.drive(run);
  return records;
}

// The most cycles in a row the loop said it tracked the target while the truth had it hidden.
int longest_tracked_while_absent(const std::vector<CycleRecord>& records) {
  int run = 0;
  int longest = 0;
  for (const CycleRecord& r : records) {
    run = !r.truth_visible && r.state == TrackState::tracking ? run + 1 : 0;
    longest = std::max(longest, run);
  }
  return longest;
}

// After each return of the target from an absence of a third of a second or more, the cycles
// until the loop tracks it again with the box on it (overlap > 0.5); -1 for one never re-acquired.
std::vector<int> reacquisition_delays(const std::vector<CycleRecord>& records) {
  std::vector<int> delays;
  int absent = 0;
  for (std::size_t k = 0; k < records.size(); ++k) {
    if (!records[k].truth_visible) {
      ++absent;
      continue;
    }
    if (absent >= 10) {
      int delay = -1;
      for (std::size_t j = k; j < records.size() && delay < 0; ++j)
        if (records[j].state == TrackState::tracking && records[j].overlap > 0.5)
          delay = static_cast<int>(j - k);
      delays.push_back(delay);
    }
    absent = 0;
  }
  return delays;
}

// The widest the table's angle ranged over any stretch the tracker did not track, from a third of
// a second into the stretch (the brake from the servo's rate).
double widest_wait(const std::vector<CycleRecord>& records) {
  double widest = 0.0;
  int untracked = 0;
  double low = 0.0;
  double high = 0.0;
  for (const CycleRecord& r : records) {
    untracked = r.state == TrackState::tracking ? 0 : untracked + 1;
    if (untracked == 10) low = high = r.table_deg;
    if (untracked < 10) continue;
    low = std::min(low, r.table_deg);
    high = std::max(high, r.table_deg);
    widest = std::max(widest, high - low);
  }
  return widest;
}

// The checks of SGT in the loop on the leaves scene, whatever the table does meanwhile:
// never "tracked" on the hidden walker for more than 5 cycles in a row, and its three returns
// (from behind the wall, from out of view, from behind the wall again) each re-acquired within
// 30 cycles. The records, for the table's own check.
std::vector<CycleRecord> expect_walker_waited_for(OnLost on_lost) {
  std::vector<CycleRecord> records = leaves_with_sgt(on_lost);
  EXPECT_LE(longest_tracked_while_absent(records), 5);
  const std::vector<int> delays = reacquisition_delays(records);
  EXPECT_EQ(delays.size(), 3u);
  for (const int d : delays) {
    EXPECT_GE(d, 0);
    EXPECT_LE(d, 30);
  }
  return records;
}

TEST(TargetWaitLoop, SgtHoldsForAHiddenWalkerAndTakesItBackWithin30Cycles) {
  const std::vector<CycleRecord> records = expect_walker_waited_for(OnLost::hold);
  EXPECT_LT(widest_wait(records), 0.05) << "the table moved while it held";
}

// The table sweeps while the walker is away, starting the way the walker went.
TEST(TargetWaitLoop, SgtSweepsForAHiddenWalkerAndTakesItBackWithin30Cycles) {
  const std::vector<CycleRecord> records = expect_walker_waited_for(OnLost::sweep);
  EXPECT_LE(widest_wait(records), TargetWaitConfig{}.sweep_span_deg);
}

}  // namespace
}  // namespace rgbt::app
