// The loop's topic: what one cycle publishes (its record, and the frames it tracked) to those who
// take it without ever making the loop wait: the recorder, the console's live view and status,
// the report. Everything outside the pipeline that watches the loop includes this, not the loop.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>

#include "calibration/drift_monitor.h"
#include "drivers/sim/sim_camera.h"
#include "tracker/tracker.h"

namespace rgbt::rig {

struct CapturedFrame {
  cv::Mat image;  // BGR8 (visible) or 8-bit grey (thermal)
  cv::Mat raw16;  // the thermal camera's Y16 counts, when it gives them
  std::int64_t timestamp_ns = 0;
  std::uint64_t sequence = 0;
  std::uint32_t flags = 0;
  drivers::sim::TruthBox truth;  // the simulator's box for this frame, when simulated
};

enum class ThermalUse {
  none,           // no thermal frame yet
  paired,         // exposed within the pairing skew of the CCD frame
  reused,         // older (or newer) than the skew, within the age limit: moved for the turn
  too_old,        // older than the age limit: the band has no weight this cycle
  uncompensated,  // the table's angle at its exposure is no longer known: no weight either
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
  TrackState state = TrackState::lost;  // the tracker's, on a tracked cycle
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

// What one cycle publishes. The frames are the loop's and last only for the call.
struct CycleSample {
  const CapturedFrame* visible = nullptr;   // the fresh CCD frame, or null when none came
  const CapturedFrame* infrared = nullptr;  // the thermal frame beside it as the camera gave it
  const CycleRecord& record;
};

// One who takes every cycle's sample on the loop's thread: it copies what it keeps and returns
// without blocking (the recorder, the console's live view, the records for the status line).
class CycleSubscriber {
 public:
  virtual ~CycleSubscriber() = default;
  virtual void on_cycle(const CycleSample& sample) = 0;
};

// The subscribers of a loop's cycles, in fixed storage. They are added and removed only while the
// loop is not cycling; each is given every sample in the order it subscribed.
class CycleTopic {
 public:
  static constexpr std::size_t capacity = 4;

  void subscribe(CycleSubscriber& subscriber);  // std::logic_error once `capacity` are in
  void unsubscribe(CycleSubscriber& subscriber);
  void publish(const CycleSample& sample) const;

 private:
  std::array<CycleSubscriber*, capacity> subscribers_{};
  std::size_t count_ = 0;
};

}  // namespace rgbt::rig
