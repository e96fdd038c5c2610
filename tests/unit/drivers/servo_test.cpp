// The visual servo's law on its own: the sign and size of its response, latency compensation,
// the rate and acceleration limits, anti-windup, holding then stopping on a lost target, and
// re-acquiring it.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "drivers/turntable/visual_servo.h"

namespace rgbt::drivers {
namespace {

constexpr std::int64_t frame_ns = 33'333'333;

ServoObservation at_px(double x, std::int64_t exposure_ns) {
  ServoObservation seen;
  seen.seen = true;
  seen.confidence = 1.0;
  seen.target_px = x;
  seen.image_centre_px = 160.0;
  seen.exposure_ns = exposure_ns;
  return seen;
}

TEST(AxisServo, TurnsTowardsTheTargetByItsBearing) {
  ServoConfig c;
  c.focal_px = 400.0;
  AxisServo servo(c);
  servo.update(at_px(160.0, 0), 0.0, 0.0, 1);
  servo.update(at_px(200.0, frame_ns), 0.0, 0.0, 1 + frame_ns);
  EXPECT_NEAR(servo.error_deg(), std::atan(40.0 / 400.0) * 180.0 / std::numbers::pi, 1e-9);
  EXPECT_GT(servo.rate_deg_s(), 0.0);  // right of centre: clockwise
  AxisServo left(c);
  left.update(at_px(160.0, 0), 0.0, 0.0, 1);
  EXPECT_LT(left.update(at_px(100.0, frame_ns), 0.0, 0.0, 1 + frame_ns), 0.0);
}

TEST(AxisServo, CountsTheTurnSinceTheFrameWasExposed) {
  AxisServo servo({});
  servo.update(at_px(160.0, 0), 0.0, 0.0, 1);
  // Seen 2° right when the table was at 10°; the table has since reached 12°: centred now.
  const double off = 400.0 * std::tan(2.0 * std::numbers::pi / 180.0);
  servo.update(at_px(160.0 + off, frame_ns), 10.0, 12.0, 1 + frame_ns);
  EXPECT_NEAR(servo.error_deg(), 0.0, 1e-9);
}

TEST(AxisServo, StaysWithinTheRateAndAccelerationLimits) {
  ServoConfig c;
  c.max_rate_deg_s = 20.0;
  c.max_accel_deg_s2 = 100.0;
  AxisServo servo(c);
  servo.update(at_px(160.0, 0), 0.0, 0.0, 1);
  double last = 0.0;
  for (int k = 1; k < 60; ++k) {
    const double rate = servo.update(at_px(300.0, k * frame_ns), 0.0, 0.0, 1 + k * frame_ns);
    EXPECT_LE(rate, 20.0);
    EXPECT_LE(rate - last, 100.0 * frame_ns / 1e9 + 1e-9);
    last = rate;
  }
  EXPECT_DOUBLE_EQ(last, 20.0);
}

TEST(AxisServo, DoesNotWindUpWhileSaturated) {
  ServoConfig c;
  c.max_rate_deg_s = 10.0;
  AxisServo servo(c);
  servo.update(at_px(160.0, 0), 0.0, 0.0, 1);
  int k = 1;
  for (; k < 300; ++k) servo.update(at_px(320.0, k * frame_ns), 0.0, 0.0, 1 + k * frame_ns);
  // The target is centred again: the command falls at once instead of unwinding an integral.
  for (int j = 0; j < 15; ++j, ++k)
    servo.update(at_px(160.0, k * frame_ns), 0.0, 0.0, 1 + k * frame_ns);
  EXPECT_LT(std::abs(servo.rate_deg_s()), 2.0);
}

TEST(AxisServo, HoldsALostTargetThenStopsThenReacquires) {
  ServoConfig c;
  c.hold_s = 0.5;
  AxisServo servo(c);
  std::int64_t t = 1;
  for (int k = 0; k < 30; ++k, t += frame_ns) servo.update(at_px(200.0, t), 0.0, 0.0, t);
  const double turning = servo.rate_deg_s();
  ServoObservation gone = at_px(0.0, t);
  gone.seen = false;
  servo.update(gone, 0.0, 0.0, t += frame_ns);
  EXPECT_EQ(servo.state(), ServoState::holding);
  EXPECT_DOUBLE_EQ(servo.rate_deg_s(), turning);
  for (int k = 0; k < 40; ++k) servo.update(gone, 0.0, 0.0, t += frame_ns);
  EXPECT_EQ(servo.state(), ServoState::lost);
  EXPECT_DOUBLE_EQ(servo.rate_deg_s(), 0.0);
  ServoObservation doubtful = at_px(200.0, t);
  doubtful.confidence = 0.1;  // below min_confidence: not believed
  servo.update(doubtful, 0.0, 0.0, t += frame_ns);
  EXPECT_EQ(servo.state(), ServoState::lost);
  t += frame_ns;
  servo.update(at_px(200.0, t), 0.0, 0.0, t);
  EXPECT_EQ(servo.state(), ServoState::tracking);
  EXPECT_GT(servo.rate_deg_s(), 0.0);
}

}  // namespace
}  // namespace rgbt::drivers
