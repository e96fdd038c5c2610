// The rig's fixed-period loop: each cycle pairs the newest CCD frame with the newest thermal frame
// young enough (moved for the table's turn between them; none, and the band unweighted, when
// there is no such frame), runs the tracker, turns the box into a turntable rate through the servo,
// and publishes a record for the non-RT consumers (status, recorder) without ever waiting for them.
// A streak of missed deadlines degrades it: tracking every other cycle, then the turntable stopped,
// until the last 30 cycles (a second) are clear again.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

#include "calibration/drift_monitor.h"
#include "drivers/turntable/turntable.h"
#include "drivers/turntable/visual_servo.h"
#include "rig/capture_thread.h"
#include "rig/cycle_topic.h"
#include "rig/frame_pairing.h"
#include "rig/loop_command.h"
#include "rig/rig_settings.h"
#include "rig/thermal_reuse.h"
#include "rt/periodic_loop.h"
#include "rt/spsc_ring.h"
#include "tracker/tracker.h"

namespace rgbt::rig {

class RigLoop {
 public:
  RigLoop(rt::Clock& clock, CaptureThread& visible, CaptureThread& infrared, Tracker& tracker,
          drivers::Turntable& table, drivers::AxisServo& servo, const RigLoopConfig& config);

  // When set, each cycle first pumps the cameras up to its deadline on this thread: the
  // virtual-clock mode, in which a run is deterministic.
  void pump_cameras_in_loop(bool pump) { pump_ = pump; }
  // The box to start tracking from; without one, the first frame's true box (simulation).
  void start_from(const Box& box) {
    start_box_ = box;
    has_start_box_ = true;
  }

  // Tracks nothing until a target command comes (the hardware rig without a start box).
  void start_idle() { idle_ = true; }

  // Who takes each cycle's record and frames: add and remove them only between runs.
  CycleTopic& topic() { return topic_; }
  // The operator's commands, taken at the start of each cycle.
  void take_commands(LoopCommandQueue* commands) { commands_ = commands; }

  // Estimates the pairs' residual misalignment every so many cycles, inside the cycle.
  void watch_alignment(calibration::DriftMonitor* monitor) { drift_ = monitor; }
  // Runs one cycle; false once a recorded stream has ended.
  bool cycle();
  void request_stop() { stop_.store(true, std::memory_order_release); }
  bool stop_requested() const { return stop_.load(std::memory_order_acquire); }

  const rt::PeriodicLoop& timing() const { return loop_; }
  // What the loop counted and timed so far: every report of it reads this, on any thread.
  const rt::LoopRegistry& figures() const { return figures_; }
  // Every cycle's record, for the status line and the summary off the loop's thread.
  rt::SpscRing<CycleRecord, 512>& records() { return records_.ring; }
  // When the last cycle began, on CLOCK_MONOTONIC whatever clock the loop runs on.
  std::int64_t heartbeat_ns() const { return heartbeat_ns_.load(std::memory_order_acquire); }

 private:
  void track(const CapturedFrame& v, const CapturedFrame* ir, CycleRecord& record);
  void hold(const CycleRecord& record);
  void follow(const TrackResult& result, const CapturedFrame& v, CycleRecord& record);
  void note_state(TrackState state);
  void watch_drift(const CapturedFrame& v, const CapturedFrame& ir, CycleRecord& record);
  const char* safety_check(std::int64_t now_ns);
  void apply(const LoopCommand& command);
  void count(const CycleRecord& record);

  // The loop's own subscriber, first on its topic: the records into a ring, counted when full.
  struct RecordQueue final : CycleSubscriber {
    explicit RecordQueue(rt::LoopRegistry& registry) : figures(registry) {}
    void on_cycle(const CycleSample& sample) override;
    rt::LoopRegistry& figures;
    rt::SpscRing<CycleRecord, 512> ring;
  };

  rt::Clock& clock_;
  CaptureThread& visible_;
  CaptureThread& infrared_;
  Tracker& tracker_;
  drivers::Turntable& table_;
  drivers::AxisServo& servo_;
  RigLoopConfig config_;
  ThermalReuse thermal_;
  TargetWait wait_;
  TrackState last_state_ = TrackState::tracking;
  rt::LoopRegistry figures_;
  rt::PeriodicLoop loop_;
  bool pump_ = false;
  CycleTopic topic_;
  LoopCommandQueue* commands_ = nullptr;
  bool idle_ = false;
  bool jogging_ = false;
  std::int64_t jog_until_ns_ = 0;  // CLOCK_MONOTONIC: the operator's time, whatever the loop's
  calibration::DriftMonitor* drift_ = nullptr;
  bool started_ = false;
  bool has_start_box_ = false;
  Box start_box_;
  std::uint64_t recent_misses() const;
  static constexpr std::size_t miss_window = 30;
  std::array<std::uint8_t, miss_window> missed_{};     // overran before this cycle, by cycle
  std::uint64_t paired_sequence_ = ~std::uint64_t{0};  // the CCD frame last paired
  std::atomic<bool> stop_{false};
  std::atomic<std::int64_t> heartbeat_ns_{0};
  RecordQueue records_{figures_};
};

}  // namespace rgbt::rig
