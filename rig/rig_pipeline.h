// The loop around a rig, set up one way for `run`, `capture` and `replay`: the capture threads
// with the configured thermal mapping, the tracker, the servo on the rig's optics, the cameras
// started, the alignment checked and the thermal band registered onto the CCD's grid (a live rig
// only), the table homed once the check has passed, the loop, and the drift watch.
#pragma once

#include <memory>
#include <optional>

#include "calibration/drift_monitor.h"
#include "rig/capture_thread.h"
#include "rig/loop_runner.h"
#include "rig/rig.h"
#include "rig/rig_alignment.h"
#include "rig/rig_loop.h"
#include "rig/rig_settings.h"

namespace rgbt::rig {

class RigPipeline {
 public:
  // `check`: the live rig's start-up check of its alignment, after which the drift is watched
  // as the settings say; none for a replay, whose frames come as they were recorded.
  RigPipeline(Rig& rig, const RigSettings& settings, const RigLoopConfig& loop,
              const StartupCheck* check);
  RigPipeline(const RigPipeline&) = delete;
  RigPipeline& operator=(const RigPipeline&) = delete;

  Rig& rig() { return rig_; }
  RigLoop& loop() { return *loop_; }
  CaptureThread& visible() { return visible_; }
  CaptureThread& thermal() { return thermal_; }
  // The calibration in force: the identity for a replay.
  const AlignmentInForce& alignment() const { return alignment_; }

  // Runs the loop to its end (loop_runner.h) on the rig's clock and turntable.
  LoopReport drive(const LoopRun& run);

 private:
  Rig& rig_;
  CaptureThread visible_;
  CaptureThread thermal_;
  std::unique_ptr<Tracker> tracker_;
  drivers::AxisServo servo_;
  AlignmentInForce alignment_;
  std::optional<calibration::DriftMonitor> drift_;  // its buffers only when it is used
  std::optional<RigLoop> loop_;
};

}  // namespace rgbt::rig
