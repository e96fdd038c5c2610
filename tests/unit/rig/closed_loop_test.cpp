// The turntable, the servo and a tracker closing the loop on the simulated rig, in virtual
// time: a target crossing at 10°/s stays centred, a target that stops is held without hunting,
// and at a soft limit the table stops and lets the target go. SGT and a ground-truth tracker
// (the control loop on its own) both drive it. The figures are printed for docs/rig.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <limits>

#include "drivers/camera/frame_conversion.h"
#include "drivers/sim/sim_camera.h"
#include "drivers/turntable/visual_servo.h"
#include "tracker/sgt/sgt_tracker.h"

namespace rgbt::drivers::sim {
namespace {

constexpr std::int64_t never = std::numeric_limits<std::int64_t>::max();
constexpr double moves_at_s = 4.0;  // homing is over by then

struct LoopRecord {
  std::vector<double> t_s;
  std::vector<double> centring;  // |box centre − image centre| / width, from the true box
  std::vector<std::int64_t> steps;
  int frames_out_of_view = 0;
  double final_angle_deg = 0.0;
  std::string final_servo_state;
};

SceneConfig scene_with(std::vector<Waypoint> path) {
  SceneConfig scene;
  scene.seed = 3;
  SimTarget target;
  target.path = std::move(path);
  target.width_deg = 4.0;
  scene.targets.push_back(target);
  return scene;
}

cv::Mat image_of(const CameraFrame& f, int type) {
  return cv::Mat(f.height, f.width, type, const_cast<std::uint8_t*>(f.data), f.stride);
}

// Runs the rig from power-on: homing, then `seconds` of tracking with the servo.
LoopRecord run_loop(const SceneConfig& scene, TurntableMechanics m, double seconds, bool use_sgt) {
  rt::VirtualClock clock(1'000'000'000'000);
  PlantConfig plant;
  plant.steps_per_degree = m.steps_per_degree();
  plant.start_angle_deg = 0.0;
  Simulator rig(clock, scene, plant);
  Turntable table(m, rig.gpio());
  rig.attach(&table);
  table.enable();
  table.home();
  rig.advance_to(clock.now_ns() + static_cast<std::int64_t>(moves_at_s * 1e9) - 200'000'000);
  EXPECT_TRUE(table.homed());
  SimCameraConfig visible_config;
  SimCameraConfig thermal_config;
  thermal_config.band = Band::thermal;
  thermal_config.noise = 0.05;
  SimCamera ccd(rig, visible_config);
  SimCamera ir(rig, thermal_config);
  CameraConfig size;
  size.width = 320;
  ccd.configure(size);
  ir.configure(size);
  ServoConfig servo_config;
  servo_config.focal_px = ccd.focal_px();
  AxisServo servo(servo_config);
  sgt::SgtTracker sgt;
  ThermalConverter thermal;
  cv::Mat grey(ir.granted().height, ir.granted().width, CV_8UC1);
  ccd.start();
  ir.start();
  LoopRecord record;
  CameraFrame v;
  CameraFrame i;
  const int frames = static_cast<int>(seconds * 30.0);
  for (int k = 0; k < frames; ++k) {
    if (ccd.next(never, v) != NextStatus::frame || ir.next(never, i) != NextStatus::frame) break;
    const TruthBox truth = ccd.last_truth();
    ServoObservation seen;
    seen.image_centre_px = v.width / 2.0;
    seen.exposure_ns = v.timestamp_ns;
    if (use_sgt) {
      thermal.convert(i, grey);
      const FrameSet pair{image_of(v, CV_8UC3), grey};
      if (k == 0) {
        sgt.init(pair, {truth.x, truth.y, truth.w, truth.h});
        seen.seen = true;
        seen.confidence = 1.0;
        seen.target_px = truth.x - 1.0 + truth.w / 2.0;
      } else {
        const TrackResult r = sgt.update(pair);
        seen.seen = r.confidence > 0.0;
        seen.confidence = r.confidence;
        seen.target_px = r.box.x - 1.0 + r.box.w / 2.0;
      }
    } else {
      seen.seen = truth.visible;
      seen.confidence = truth.visible ? 1.0 : 0.0;
      seen.target_px = truth.x - 1.0 + truth.w / 2.0;
    }
    table.set_rate(
        servo.update(seen, table.angle_at(v.timestamp_ns), table.angle_deg(), clock.now_ns()));
    record.t_s.push_back(rig.seconds_at(v.timestamp_ns));
    record.steps.push_back(table.position_steps());
    if (!truth.visible) {
      ++record.frames_out_of_view;
      record.centring.push_back(1.0);
    } else {
      record.centring.push_back(std::abs(truth.x - 1.0 + truth.w / 2.0 - v.width / 2.0) / v.width);
    }
  }
  record.final_angle_deg = rig.table_angle_deg();
  record.final_servo_state = to_string(servo.state());
  return record;
}

double percentile(std::vector<double> values, double p) {
  std::sort(values.begin(), values.end());
  return values[static_cast<std::size_t>(p * static_cast<double>(values.size() - 1))];
}

std::vector<double> after(const LoopRecord& r, double t_s) {
  std::vector<double> kept;
  for (std::size_t k = 0; k < r.t_s.size(); ++k)
    if (r.t_s[k] >= t_s) kept.push_back(r.centring[k]);
  return kept;
}

// 10°/s from 0° to 80°, starting as the loop starts.
SceneConfig crossing() { return scene_with({{moves_at_s, 0.0}, {moves_at_s + 8.0, 80.0}}); }

TEST(ClosedLoop, KeepsACrossingTargetCentredWithTheTrueBox) {
  const LoopRecord r = run_loop(crossing(), {}, 8.0, false);
  const double p95 = percentile(after(r, moves_at_s + 1.0), 0.95);
  std::printf(
      "ground-truth tracker, 10 deg/s crossing: centring error p95 %.2f%% of the width, "
      "max %.2f%%\n",
      100 * p95, 100 * percentile(after(r, moves_at_s + 1.0), 1.0));
  EXPECT_LT(p95, 0.05);
  EXPECT_EQ(r.frames_out_of_view, 0);
}

TEST(ClosedLoop, KeepsACrossingTargetCentredWithSgt) {
  const LoopRecord r = run_loop(crossing(), {}, 8.0, true);
  const double p95 = percentile(after(r, moves_at_s + 1.0), 0.95);
  std::printf("SGT, 10 deg/s crossing: centring error p95 %.2f%% of the width, max %.2f%%\n",
              100 * p95, 100 * percentile(after(r, moves_at_s + 1.0), 1.0));
  EXPECT_LT(p95, 0.05);
  EXPECT_EQ(r.frames_out_of_view, 0);
}

TEST(ClosedLoop, HoldsAStoppedTargetWithoutHunting) {
  const SceneConfig stops = scene_with({{moves_at_s, 0.0}, {moves_at_s + 3.0, 30.0}});
  const LoopRecord r = run_loop(stops, {}, 10.0, false);
  std::int64_t low = std::numeric_limits<std::int64_t>::max();
  std::int64_t high = std::numeric_limits<std::int64_t>::min();
  for (std::size_t k = 0; k < r.t_s.size(); ++k) {
    if (r.t_s[k] < moves_at_s + 7.0) continue;
    low = std::min(low, r.steps[k]);
    high = std::max(high, r.steps[k]);
  }
  std::printf("stopped target: table moved %lld steps over the last 3 s, final error %.2f%%\n",
              static_cast<long long>(high - low), 100 * r.centring.back());
  EXPECT_LE(high - low, 1);
  EXPECT_LT(r.centring.back(), 0.01);
}

TEST(ClosedLoop, StopsAtASoftLimitAndLetsTheTargetGo) {
  TurntableMechanics m;
  m.soft_max_deg = 30.0;
  const LoopRecord r = run_loop(crossing(), m, 10.0, false);
  std::printf("soft limit at 30 deg: table stopped at %.3f deg, target out of view in %d frames\n",
              r.final_angle_deg, r.frames_out_of_view);
  EXPECT_NEAR(r.final_angle_deg, 30.0, 1.0 / m.steps_per_degree());
  EXPECT_GT(r.frames_out_of_view, 30);
  EXPECT_EQ(r.final_servo_state, "lost");
}

}  // namespace
}  // namespace rgbt::drivers::sim
