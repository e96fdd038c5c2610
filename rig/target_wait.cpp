// The hold and the sweep: a triangle wave between the span's ends that turns back early enough to
// stop inside them.
#include "rig/target_wait.h"

#include <algorithm>

namespace rgbt::rig {

void TargetWait::saw_target(double bearing_deg) {
  if (bearing_deg != bearing_deg_) direction_ = bearing_deg > bearing_deg_ ? 1.0 : -1.0;
  bearing_deg_ = bearing_deg;
}

double TargetWait::low_deg() const {
  const double low = std::max(bearing_deg_ - config_.sweep_span_deg / 2.0, mechanics_.soft_min_deg);
  return std::min(low, mechanics_.soft_max_deg - config_.sweep_span_deg);
}

double TargetWait::high_deg() const {
  return std::min(low_deg() + config_.sweep_span_deg, mechanics_.soft_max_deg);
}

double TargetWait::rate(double angle_deg) {
  if (config_.on_lost == OnLost::hold) return 0.0;
  // How far the table runs on before it is told to turn back (up to a period) and after (v² / 2a).
  const double v = config_.sweep_rate_deg_s;
  const double braking = v * period_s_ + v * v / (2.0 * mechanics_.max_accel_deg_s2);
  if (angle_deg >= high_deg() - braking) direction_ = -1.0;
  if (angle_deg <= low_deg() + braking) direction_ = 1.0;
  return direction_ * v;
}

}  // namespace rgbt::rig
