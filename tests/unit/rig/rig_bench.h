// The simulated rig's loop on a virtual clock with a tracker of fixed cost, for the tests of the
// loop and of what drives it (the console).
#pragma once

#include <memory>
#include <vector>

#include "app/rig_config.h"
#include "rig/rig_loop.h"
#include "rig/simulated_rig.h"

namespace rgbt::app {

// The tests reach the rooms the application assembles.
using namespace rig;

// A tracker that costs a fixed stretch of virtual time: overruns on demand.
class SlowTracker final : public Tracker {
 public:
  explicit SlowTracker(rt::Clock& clock) : clock_(clock) {}
  Modalities uses() const override { return {true, true}; }
  void init(const FrameSet&, const Box& box) override { box_ = box; }
  TrackResult update(const FrameSet&) override {
    clock_.sleep_until_ns(clock_.now_ns() + cost_ns);
    return {box_, 1.0, TrackState::tracking};
  }
  std::int64_t cost_ns = 0;

 private:
  rt::Clock& clock_;
  Box box_;
};

struct Bench {
  explicit Bench(const RigConfig& config = small(), const RigLoopConfig& loop_config = {})
      : sim(clock, config),
        visible(sim.ccd(), CaptureBand::visible),
        thermal(sim.thermal(), CaptureBand::thermal),
        tracker(sim.simulator()),
        servo(servo_for(sim)) {
    sim.home();
    sim.ccd().start();
    sim.thermal().start();
    loop = std::make_unique<RigLoop>(sim.simulator(), visible, thermal, tracker, sim.table(), servo,
                                     loop_config);
    loop->pump_cameras_in_loop(true);
  }
  static RigConfig small() {
    RigConfig c = default_rig_config();
    c.sim.width = 160;
    c.sim.height = 120;
    return c;
  }
  static RigConfig lagged(double thermal_lag_ms) {
    RigConfig c = small();
    c.sim.thermal_lag_ms = thermal_lag_ms;
    return c;
  }
  static drivers::ServoConfig servo_for(SimulatedRig& s) {
    drivers::ServoConfig c;
    c.focal_px = s.ccd().focal_px();
    return c;
  }
  std::vector<CycleRecord> cycles(int n) {
    std::vector<CycleRecord> out;
    CycleRecord r;
    for (int k = 0; k < n; ++k) {
      loop->cycle();
      while (loop->records().pop(r)) out.push_back(r);
    }
    return out;
  }
  rt::VirtualClock clock{1'000'000'000};
  SimulatedRig sim;
  CaptureThread visible;
  CaptureThread thermal;
  SlowTracker tracker;
  drivers::AxisServo servo;
  std::unique_ptr<RigLoop> loop;
};

}  // namespace rgbt::app
