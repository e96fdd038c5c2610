// Watching the alignment on live, registered pairs: the drift estimator every Nth cycle, its
// confident estimates smoothed over time, and whether the smoothed residual is past tolerance.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>

#include "calibration/alignment_estimator.h"

namespace rgbt::calibration {

struct DriftMonitorConfig {
  AlignmentEstimatorConfig estimator;
  int every = 30;          // cycles between estimates; 0: never
  double smoothing = 0.2;  // weight of each new estimate in the smoothed residual
  double tolerance_px = 1.0;
  // The two cameras expose a few milliseconds apart, so while the table turns the scene has moved
  // between them: an estimate then would read that motion as misalignment. Above this predicted
  // shift the estimate waits for a calmer cycle.
  double max_motion_px = 0.1;
};

struct DriftState {
  double dx = 0.0;  // the smoothed residual shift, IR → RGB, in frame pixels
  double dy = 0.0;
  bool known = false;     // at least one valid estimate so far
  bool exceeded = false;  // |(dx, dy)| > tolerance
  std::uint64_t estimates = 0;
  std::uint64_t refused = 0;   // estimates not confident enough to count
  std::uint64_t deferred = 0;  // due cycles passed over because the table was turning
};

// Fixed memory: the estimator's buffers are sized here; observe() and advance() allocate nothing.
class DriftMonitor {
 public:
  explicit DriftMonitor(const DriftMonitorConfig& config);

  // Every Nth cycle, and each cycle after one deferred until an estimate starts; never while one
  // is under way.
  bool due(std::uint64_t cycle) const {
    return c_.every > 0 && !estimator_.under_way() && (deferred_ || cycle % c_.every == 0);
  }
  // Starts an estimate on this pair: its first stage, the frames copied. `motion_px`: how far the
  // table's turning moved the scene between the two exposures. Returns whether it started (false:
  // deferred).
  bool observe(const cv::Mat& visible, const cv::Mat& infrared, double motion_px);
  // Runs the next stage of an estimate under way, one per cycle, so that no cycle carries the
  // whole estimate; the last stage updates state(). Returns whether there was a stage to run.
  bool advance();
  const DriftState& state() const { return state_; }

 private:
  DriftMonitorConfig c_;
  AlignmentEstimator estimator_;
  DriftState state_;
  bool deferred_ = false;
};

}  // namespace rgbt::calibration
