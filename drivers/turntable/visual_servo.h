// The visual servo for one axis: the tracked box's pixel error becomes an angle error through
// the focal length, compensated for the table's motion since the frame was exposed, and a PI
// law with a settling deadband, anti-windup and rate and acceleration limits turns it into a rate
// command. Pan is one AxisServo on x; a tilt axis would be a second on y.
#pragma once

#include <cstdint>

namespace rgbt::drivers {

struct ServoConfig {
  double focal_px = 400.0;    // the camera's focal length along this axis, in pixels
  double kp = 5.0;            // deg/s of rate per degree of error
  double ki = 6.0;            // deg/s of rate per degree·second of error: poles at −2 and −3/s
  double deadband_deg = 0.1;  // a still target this close is held with the table at rest
  double settle_rate_deg_s = 0.5;  // "still": the integral (the target's rate) below this
  double max_rate_deg_s = 60.0;
  double max_accel_deg_s2 = 240.0;
  double max_integral_deg_s = 30.0;  // the integral term's share of the rate, at most
  double min_confidence = 0.3;       // below it the tracker's box is not believed
  double hold_s = 0.5;               // how long to keep turning on a lost target before stopping
};

enum class ServoState { tracking, holding, lost };
const char* to_string(ServoState state);

// One observation: where the target was in a frame and when that frame was exposed.
struct ServoObservation {
  bool seen = false;  // the tracker reports a target
  double confidence = 0.0;
  double target_px = 0.0;  // the box centre along this axis
  double image_centre_px = 0.0;
  std::int64_t exposure_ns = 0;
};

class AxisServo {
 public:
  explicit AxisServo(const ServoConfig& config);

  // The rate command (deg/s) for the table. `angle_at_exposure_deg` comes from the turntable's
  // angle history, `angle_now_deg` is where it is at `now_ns`.
  double update(const ServoObservation& seen, double angle_at_exposure_deg, double angle_now_deg,
                std::int64_t now_ns);

  ServoState state() const { return state_; }
  double error_deg() const { return error_deg_; }  // the target's bearing minus the table's, now
  double rate_deg_s() const { return rate_; }
  const ServoConfig& config() const { return c_; }

 private:
  double limited(double wanted, double dt) const;

  ServoConfig c_;
  ServoState state_ = ServoState::lost;
  bool settled_ = false;
  double integral_ = 0.0;  // deg/s
  double rate_ = 0.0;
  double error_deg_ = 0.0;
  std::int64_t last_update_ns_ = 0;
  std::int64_t last_seen_ns_ = 0;
};

}  // namespace rgbt::drivers
