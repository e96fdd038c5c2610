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

#include "app/capture_thread.h"
#include "app/loop_command.h"
#include "app/thermal_reuse.h"
#include "calibration/drift_monitor.h"
#include "drivers/turntable/turntable.h"
#include "drivers/turntable/visual_servo.h"
#include "rt/periodic_loop.h"
#include "rt/spsc_ring.h"
#include "tracker/tracker.h"

namespace rgbt::app {

struct RigLoopConfig {
  std::int64_t period_ns = 33'333'333;
  std::int64_t skew_ns = 20'000'000;  // a CCD and a thermal frame further apart are not a pair:
                                      // the thermal frame is one reused from earlier
  // A thermal frame exposed longer than this before (or after) the CCD frame is not used: the
  // band has no weight that cycle. 60 ms: with a Lepton's 8.7 Hz beside a 30 Hz CCD, older
  // frames cost the simulated rig its target at the thermal crossover (docs/rig.md). Only for a
  // thermal camera slower than the loop; for one as fast, the limit is the skew.
  std::int64_t thermal_max_age_ns = 60'000'000;
  std::int64_t phase_ns = 15'000'000;  // the first deadline after start: mid-frame, when the
                                       // cameras started together just before, so both frames
                                       // of a pair have arrived when the loop wakes
  std::uint64_t degrade_after = 3;     // consecutive overruns before tracking every other cycle
  std::uint64_t stop_after = 10;       // … before the turntable is stopped
  std::int64_t camera_stall_ns = 1'000'000'000;  // no frame this long: the turntable is stopped
};

// The tracker's patch weights in two numbers: how much of the box it trusts as target.
struct PatchWeightSummary {
  double mean = 0.0;
  int suppressed = 0;  // patches weighted under ¾ of the box's largest weight: background
};

PatchWeightSummary summarise(const PatchWeights& weights);

// One cycle's outcome, for the status line, the recorder and the summary.
struct CycleRecord {
  std::uint64_t cycle = 0;
  std::int64_t deadline_ns = 0;
  std::int64_t lateness_ns = 0;
  std::int64_t compute_ns = 0;  // of the previous cycle
  std::int64_t tracker_ns = 0;  // the tracker's share of this cycle, on the real clock
  std::uint64_t skipped = 0;
  bool paired = false;  // tracked with a thermal frame, its pair or one reused (`thermal`)
  ThermalUse thermal = ThermalUse::none;
  std::int64_t thermal_age_ns = 0;  // the CCD frame's exposure minus the thermal frame's
  double thermal_shift_px = 0.0;    // the thermal frame moved right this far for the table's turn
  bool tracked = false;
  bool started = false;  // the tracker started on this cycle's frame, on the target's box
  bool idle = false;     // no target: waiting for one, or the operator drives the table
  Box box;
  double confidence = 0.0;
  double visible_weight = 0.0;
  double infrared_weight = 0.0;
  PatchWeightSummary patch_weights;
  double table_deg = 0.0;
  double table_at_exposure_deg = 0.0;
  double centre_error_px = 0.0;
  bool truth_visible = false;  // simulation only: the true box and its overlap with the track
  Box truth;
  double overlap = 0.0;
  std::uint64_t visible_sequence = 0;
  std::uint64_t infrared_sequence = 0;
  const char* safety = "";        // why the turntable is held, if it is
  calibration::DriftState drift;  // the alignment as watched so far
  std::int64_t drift_ns = 0;      // the drift estimate's share of this cycle: one stage
};

// Takes each tracked pair as the loop finishes with it, without blocking (the recorder).
class PairTap {
 public:
  virtual ~PairTap() = default;
  virtual void offer(const CapturedFrame& visible, const CapturedFrame& infrared,
                     const CycleRecord& record) = 0;
};

// Takes the newest frames of every cycle that has them, tracked or not, without blocking (the
// console's live view). `infrared` is null when the cycle has no thermal frame.
class ViewTap {
 public:
  virtual ~ViewTap() = default;
  virtual void show(const CapturedFrame& visible, const CapturedFrame* infrared,
                    const CycleRecord& record) = 0;
};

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

  void tap(PairTap* tap) { tap_ = tap; }
  void view(ViewTap* view) { view_ = view; }
  // The operator's commands, taken at the start of each cycle.
  void take_commands(LoopCommandQueue* commands) { commands_ = commands; }

  // Estimates the pairs' residual misalignment every so many cycles, inside the cycle.
  void watch_alignment(calibration::DriftMonitor* monitor) { drift_ = monitor; }
  // Runs one cycle; false once a recorded stream has ended.
  bool cycle();
  void request_stop() { stop_.store(true, std::memory_order_release); }
  bool stop_requested() const { return stop_.load(std::memory_order_acquire); }

  const rt::PeriodicLoop& timing() const { return loop_; }
  rt::SpscRing<CycleRecord, 512>& records() { return records_; }
  std::uint64_t records_dropped() const { return records_dropped_; }
  // CCD frames tracked without a thermal frame, or not tracked for want of one to start on.
  std::uint64_t unpaired() const { return unpaired_; }
  std::uint64_t camera_drops() const { return visible_.dropped() + infrared_.dropped(); }
  // When the last cycle began, on CLOCK_MONOTONIC whatever clock the loop runs on.
  std::int64_t heartbeat_ns() const { return heartbeat_ns_.load(std::memory_order_acquire); }

 private:
  struct Pair {
    const CapturedFrame* visible;
    const CapturedFrame* infrared;
  };
  Pair closest_pair(const CapturedFrame* ccd, const CapturedFrame* thermal) const;
  void track(const CapturedFrame& v, const CapturedFrame* ir, CycleRecord& record);
  void hold(const CycleRecord& record);
  void watch_drift(const CapturedFrame& v, const CapturedFrame& ir, CycleRecord& record);
  const char* safety_check(std::int64_t now_ns);
  void apply(const LoopCommand& command);

  rt::Clock& clock_;
  CaptureThread& visible_;
  CaptureThread& infrared_;
  Tracker& tracker_;
  drivers::Turntable& table_;
  drivers::AxisServo& servo_;
  RigLoopConfig config_;
  ThermalReuse thermal_;
  rt::PeriodicLoop loop_;
  bool pump_ = false;
  PairTap* tap_ = nullptr;
  ViewTap* view_ = nullptr;
  LoopCommandQueue* commands_ = nullptr;
  bool idle_ = false;
  calibration::DriftMonitor* drift_ = nullptr;
  bool started_ = false;
  bool has_start_box_ = false;
  Box start_box_;
  std::uint64_t recent_misses() const;
  static constexpr std::size_t miss_window = 30;
  std::array<std::uint8_t, miss_window> missed_{};  // overran before this cycle, by cycle
  std::uint64_t unpaired_ = 0;
  std::uint64_t paired_sequence_ = ~std::uint64_t{0};  // the CCD frame last paired
  std::uint64_t records_dropped_ = 0;
  std::atomic<bool> stop_{false};
  std::atomic<std::int64_t> heartbeat_ns_{0};
  rt::SpscRing<CycleRecord, 512> records_;
};

}  // namespace rgbt::app
