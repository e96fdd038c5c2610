// Exponential smoothing of the drift estimates, so one bad frame cannot raise a warning.
#include "calibration/drift_monitor.h"

#include <cmath>

namespace rgbt::calibration {

DriftMonitor::DriftMonitor(const DriftMonitorConfig& config)
    : c_(config), estimator_(config.estimator) {}

bool DriftMonitor::observe(const cv::Mat& visible, const cv::Mat& infrared, double motion_px) {
  deferred_ = std::abs(motion_px) > c_.max_motion_px;
  if (deferred_) {
    ++state_.deferred;
    return false;
  }
  estimator_.start(visible, infrared);
  return true;
}

bool DriftMonitor::advance() {
  if (!estimator_.under_way()) return false;
  if (!estimator_.advance()) return true;
  const AlignmentShift& shift = estimator_.result();
  ++state_.estimates;
  if (!shift.valid) {
    ++state_.refused;
    return true;
  }
  const double a = state_.known ? c_.smoothing : 1.0;
  state_.dx += a * (shift.dx - state_.dx);
  state_.dy += a * (shift.dy - state_.dy);
  state_.known = true;
  state_.exceeded = std::hypot(state_.dx, state_.dy) > c_.tolerance_px;
  return true;
}

}  // namespace rgbt::calibration
