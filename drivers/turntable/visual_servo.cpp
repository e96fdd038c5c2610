// The PI servo law and its low-confidence behaviour.
#include "drivers/turntable/visual_servo.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace rgbt::drivers {
namespace {

double seconds(std::int64_t ns) { return static_cast<double>(ns) / 1e9; }

}  // namespace

const char* to_string(ServoState state) {
  switch (state) {
    case ServoState::tracking:
      return "tracking";
    case ServoState::holding:
      return "holding";
    case ServoState::lost:
      return "lost";
  }
  return "?";
}

AxisServo::AxisServo(const ServoConfig& config) : c_(config) {}

// Within the rate limit, and no further from the last command than the acceleration allows.
double AxisServo::limited(double wanted, double dt) const {
  const double step = c_.max_accel_deg_s2 * dt;
  return std::clamp(std::clamp(wanted, -c_.max_rate_deg_s, c_.max_rate_deg_s), rate_ - step,
                    rate_ + step);
}

double AxisServo::update(const ServoObservation& seen, double angle_at_exposure_deg,
                         double angle_now_deg, std::int64_t now_ns) {
  const double dt =
      last_update_ns_ == 0 ? 0.0 : std::clamp(seconds(now_ns - last_update_ns_), 0.0, 0.2);
  last_update_ns_ = now_ns;
  if (!seen.seen || seen.confidence < c_.min_confidence) {
    // Keep turning for a while (a short occlusion), then stop and forget the integral.
    if (state_ == ServoState::tracking) state_ = ServoState::holding;
    if (state_ == ServoState::holding && seconds(now_ns - last_seen_ns_) > c_.hold_s) {
      state_ = ServoState::lost;
      integral_ = 0.0;
    }
    rate_ = state_ == ServoState::holding ? rate_ : limited(0.0, dt);
    return rate_;
  }
  if (state_ == ServoState::lost) integral_ = 0.0;  // re-acquired: start afresh
  state_ = ServoState::tracking;
  last_seen_ns_ = now_ns;
  // Bearing of the target when exposed, less where the table is now: the latency compensation.
  const double off_axis_deg =
      std::atan2(seen.target_px - seen.image_centre_px, c_.focal_px) * 180.0 / std::numbers::pi;
  error_deg_ = angle_at_exposure_deg + off_axis_deg - angle_now_deg;
  // A still target inside the deadband is held with the table at rest; it takes twice the
  // deadband to start again, so the table does not hunt around a step.
  if (settled_) {
    settled_ = std::abs(error_deg_) <= 2.0 * c_.deadband_deg;
  } else {
    settled_ = std::abs(error_deg_) < c_.deadband_deg && std::abs(integral_) < c_.settle_rate_deg_s;
  }
  if (settled_) {
    integral_ = 0.0;
    rate_ = limited(0.0, dt);
    return rate_;
  }
  const double proportional = c_.kp * error_deg_;
  const bool saturated = std::abs(proportional + integral_) >= c_.max_rate_deg_s;
  // Anti-windup: integrate only while the output has room, or when the error unwinds it.
  if (!saturated || error_deg_ * integral_ < 0.0)
    integral_ = std::clamp(integral_ + c_.ki * error_deg_ * dt, -c_.max_integral_deg_s,
                           c_.max_integral_deg_s);
  rate_ = limited(proportional + integral_, dt);
  return rate_;
}

}  // namespace rgbt::drivers
