// The rig loop's safety rules on the simulated rig, in virtual time: the turntable is enabled
// only while both cameras deliver, deadlines are kept and no e-stop is latched (which it names);
// overruns degrade tracking to every other cycle and then stop the table; records reach a
// consumer that drains them; a loop that stops beating has its table disabled by the watchdog.
#include "rig/rig_loop.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "rig/loop_runner.h"
#include "tests/unit/rig/rig_bench.h"

namespace rgbt::app {

// The tests reach the rooms the application assembles.
using namespace rig;
namespace {

TEST(RigLoop, TracksEveryPairAndEnablesTheTableWhileHealthy) {
  Bench b;
  const std::vector<CycleRecord> records = b.cycles(30);
  ASSERT_EQ(records.size(), 30u);
  int tracked = 0;
  for (const CycleRecord& r : records) tracked += r.tracked && r.paired ? 1 : 0;
  EXPECT_EQ(tracked, 30);
  EXPECT_STREQ(records.back().safety, "");
  EXPECT_TRUE(b.sim.simulator().gpio().level(drivers::GpioLine::enable));
  EXPECT_EQ(b.loop->timing().misses(), 0u);
}

// Free-running cameras: whatever the thermal camera's phase, each CCD frame is paired with the
// thermal frame nearest it, even when that one arrives after the loop has woken.
TEST(RigLoop, PairsFreeRunningCamerasWhateverTheirPhase) {
  // The thermal camera's lag and the loop's wake-up both across one 33 ms period.
  for (int lag_ms = 0; lag_ms < 33; lag_ms += 4) {
    for (int wake_ms = 1; wake_ms < 33; wake_ms += 6) {
      RigLoopConfig waking;
      waking.phase_ns = wake_ms * 1'000'000;
      Bench b(Bench::lagged(lag_ms), waking);
      const std::vector<CycleRecord> records = b.cycles(30);
      int paired = 0;
      for (const CycleRecord& r : records) paired += r.tracked && r.paired ? 1 : 0;
      EXPECT_GE(paired, 29) << "thermal " << lag_ms << " ms behind, loop " << wake_ms << " ms in";
      EXPECT_EQ(b.loop->figures().count(rt::LoopCount::unpaired),
                records.size() - static_cast<std::size_t>(paired));
    }
  }
}

// With nothing paired there is nothing to follow: the servo holds briefly, then stops the table
// instead of leaving it at its last rate to run into a limit.
TEST(RigLoop, ATableWithNothingPairedComesToRest) {
  RigLoopConfig strict;
  strict.skew_ns = 1'000'000;             // 1 ms: a thermal camera 8 ms behind never pairs…
  strict.thermal_max_age_ns = 1'000'000;  // …nor is reused, so the tracker never starts
  Bench b(Bench::lagged(8.0), strict);
  b.cycles(2);
  b.sim.table().set_rate(20.0);
  const std::vector<CycleRecord> records = b.cycles(60);  // 2 s
  for (const CycleRecord& r : records) EXPECT_FALSE(r.paired);
  EXPECT_NEAR(b.sim.table().rate_deg_s(), 0.0, 1e-9);
  EXPECT_LT(std::abs(b.sim.table().angle_deg()), 30.0);
}

TEST(RigLoop, AStalledCameraDisablesTheTableUntilFramesReturn) {
  Bench b;
  b.cycles(10);
  b.sim.thermal().stop();                                 // the thermal camera stops delivering
  const std::vector<CycleRecord> records = b.cycles(45);  // 1.5 s
  EXPECT_STREQ(records.back().safety, "thermal camera stalled");
  b.cycles(2);
  EXPECT_FALSE(b.sim.simulator().gpio().level(drivers::GpioLine::enable));
  b.sim.thermal().start();
  const std::vector<CycleRecord> after = b.cycles(5);
  EXPECT_STREQ(after.back().safety, "");
  b.cycles(1);
  EXPECT_TRUE(b.sim.simulator().gpio().level(drivers::GpioLine::enable));
}

// The e-stop latches in the step thread; the loop, which would enable the table, says why it
// cannot.
TEST(RigLoop, ALatchedEStopHoldsTheTableAndSaysWhy) {
  Bench b;
  b.cycles(5);
  b.sim.simulator().gpio().drive_input(drivers::GpioLine::estop, true);
  b.cycles(2);
  b.sim.simulator().gpio().drive_input(drivers::GpioLine::estop, false);  // released, not reset
  const std::vector<CycleRecord> records = b.cycles(3);
  EXPECT_STREQ(records.back().safety, "e-stop input");
  EXPECT_FALSE(b.sim.simulator().gpio().level(drivers::GpioLine::enable));
  EXPECT_EQ(b.sim.table().state(), drivers::TurntableState::fault);
}

TEST(RigLoop, OverrunsDegradeTrackingThenStopTheTable) {
  Bench b;
  b.cycles(5);
  b.tracker.cost_ns = 40'000'000;  // longer than the 33.3 ms period
  const std::vector<CycleRecord> records = b.cycles(40);
  EXPECT_GT(b.loop->timing().misses(), 10u);
  // From three overruns in a second, every other cycle skips tracking so the loop can catch up.
  int skipped = 0;
  for (std::size_t k = 10; k < records.size(); ++k) skipped += records[k].tracked ? 0 : 1;
  EXPECT_GT(skipped, 5);
  EXPECT_STREQ(records.back().safety, "deadlines missed");
  b.cycles(1);
  EXPECT_FALSE(b.sim.simulator().gpio().level(drivers::GpioLine::enable));
  b.tracker.cost_ns = 0;
  b.cycles(30);  // a clear second
  EXPECT_STREQ(b.cycles(1).back().safety, "");
}

// The hardware rig without a start box: nothing is tracked and the table is left alone until a
// target comes through the command ring, and then it is tracked from the next cycle.
TEST(RigLoop, StartedIdleItTracksNothingUntilATargetComes) {
  Bench b;
  LoopCommandQueue commands;
  b.loop->take_commands(&commands);
  b.loop->start_idle();
  for (const CycleRecord& r : b.cycles(30)) {
    EXPECT_TRUE(r.idle);
    EXPECT_FALSE(r.tracked);
  }
  EXPECT_NEAR(b.sim.table().rate_deg_s(), 0.0, 1e-9);
  ASSERT_TRUE(commands.send({LoopCommandKind::target, {30, 20, 24, 40}, 0}));
  const CycleRecord next = b.cycles(1).back();
  EXPECT_TRUE(next.tracked);
  EXPECT_FALSE(next.idle);
  EXPECT_EQ(next.box.x, 30.0);
  EXPECT_EQ(next.box.h, 40.0);
}

// drive_loop's watchdog in real time: while the loop beats the table stays enabled; once no cycle
// has begun for 10 periods (330 ms) the table is disabled, whatever the loop's own clock says.
TEST(LoopWatchdog, DisablesTheTableOnceTheLoopStopsBeating) {
  Bench b;
  b.cycles(3);
  ASSERT_TRUE(b.sim.simulator().gpio().level(drivers::GpioLine::enable));
  LoopRun virtual_time;
  virtual_time.virtual_clock = true;
  EXPECT_EQ(watch_loop(*b.loop, b.sim.table(), virtual_time), nullptr);
  const LoopRun real_time;
  const std::unique_ptr<LoopWatchdog> watchdog = watch_loop(*b.loop, b.sim.table(), real_time);
  ASSERT_NE(watchdog, nullptr);
  for (int k = 0; k < 25; ++k) {  // half a second of cycles every 20 ms: beating
    b.cycles(1);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  EXPECT_FALSE(watchdog->tripped());
  EXPECT_TRUE(b.sim.simulator().gpio().level(drivers::GpioLine::enable));
  b.sim.table().service(b.clock.now_ns());  // the step thread runs on while the loop stalls
  std::this_thread::sleep_for(std::chrono::milliseconds(600));  // stalled: no cycle begins
  EXPECT_TRUE(watchdog->tripped());
  b.sim.table().service(b.clock.now_ns());  // the step thread's next service takes the request
  EXPECT_FALSE(b.sim.simulator().gpio().level(drivers::GpioLine::enable));
  EXPECT_EQ(b.sim.table().state(), drivers::TurntableState::disabled);
}

}  // namespace
}  // namespace rgbt::app
