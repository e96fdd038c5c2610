// Exponential smoothing of the drift estimates, so one bad frame cannot raise a warning.
#include "calibration/drift_monitor.h"

#include <cmath>

namespace rgbt::calibration {

DriftMonitor::DriftMonitor(const DriftMonitorConfig& config)
    : c_(config), estimator_(config.estimator) {}

void DriftMonitor::observe(const cv::Mat& visible, const cv::Mat& infrared) {
  const AlignmentShift shift = estimator_.estimate(visible, infrared);
  ++state_.estimates;
  if (!shift.valid) {
    ++state_.refused;
    return;
  }
  const double a = state_.known ? c_.smoothing : 1.0;
  state_.dx += a * (shift.dx - state_.dx);
  state_.dy += a * (shift.dy - state_.dy);
  state_.known = true;
  state_.exceeded = std::hypot(state_.dx, state_.dy) > c_.tolerance_px;
}

}  // namespace rgbt::calibration
