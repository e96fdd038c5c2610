// A thermal camera slower than the loop, on the simulated rig in virtual time: an older thermal
// frame is moved by the table's turn since its exposure before it is tracked with (and one
// exposed with the CCD's is left as it is), and one too old gives the thermal band no weight.
#include "rig/thermal_reuse.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <opencv2/imgproc.hpp>

#include "calibration/turn_compensation.h"
#include "rig/rig_loop.h"
#include "rig/simulated_rig.h"
#include "tests/unit/rig/rig_bench.h"
#include "tracker/sgt/sgt_tracker.h"

namespace rgbt::app {

// The tests reach the rooms the application assembles.
using namespace rig;
namespace {

// A copy of a captured frame that outlives the capture's slot.
CapturedFrame kept(const CapturedFrame& f) {
  CapturedFrame copy = f;
  copy.image = f.image.clone();
  return copy;
}

// How far right `moved` lies from `reference`, in pixels, over the whole frame.
double offset_px(const cv::Mat& moved, const cv::Mat& reference) {
  cv::Mat a;
  cv::Mat b;
  moved.convertTo(a, CV_32F);
  reference.convertTo(b, CV_32F);
  return cv::phaseCorrelate(b, a).x;
}

// Where the target of `reference`'s box `box` (with a margin of background) lies in `frame`:
// how far right of the box, to a fraction of a pixel (a parabola through the best match).
double box_offset_px(const cv::Mat& frame, const cv::Mat& reference,
                     const drivers::sim::TruthBox& box) {
  constexpr int margin = 4;
  constexpr int search = 40;
  const cv::Rect target(static_cast<int>(std::lround(box.x)) - margin,
                        static_cast<int>(std::lround(box.y)) - margin,
                        static_cast<int>(std::lround(box.w)) + 2 * margin,
                        static_cast<int>(std::lround(box.h)) + 2 * margin);
  const cv::Rect around(target.x - search, target.y, target.width + 2 * search, target.height);
  cv::Mat score;
  cv::matchTemplate(frame(around), reference(target), score, cv::TM_CCOEFF_NORMED);
  cv::Point best;
  cv::minMaxLoc(score, nullptr, nullptr, nullptr, &best);
  double fraction = 0.0;
  if (best.x > 0 && best.x < score.cols - 1) {
    const float l = score.at<float>(0, best.x - 1);
    const float c = score.at<float>(0, best.x);
    const float r = score.at<float>(0, best.x + 1);
    fraction = 0.5 * (l - r) / (l - 2.0f * c + r);
  }
  return best.x + fraction - search;
}

// Exposures taken together need no move: the frame comes out the same bytes, 8-bit and 16-bit,
// also when the table turned by far less than the weights' 1/256 px. A turn after one such moves
// the frame again, as a compensation that never saw the unmoved one does.
TEST(PanCompensation, AFrameExposedWithTheCcdsComesOutAsItIsAndATurnAfterItMovesAgain) {
  cv::Mat grey(48, 64, CV_8UC1);
  cv::randu(grey, 0, 256);
  cv::Mat counts;
  grey.convertTo(counts, CV_16UC1, 200.0);
  calibration::PanCompensation pan(64, 80.0);
  cv::Mat moved(grey.size(), CV_8UC1);
  cv::Mat moved16(grey.size(), CV_16UC1);
  for (const double to_deg : {12.0, 12.0 + 1e-6}) {
    pan.turn(12.0, to_deg);
    pan.move(grey, moved);
    pan.move(counts, moved16);
    EXPECT_EQ(cv::norm(moved, grey, cv::NORM_INF), 0) << "to " << to_deg << "°";
    EXPECT_EQ(cv::norm(moved16, counts, cv::NORM_INF), 0) << "to " << to_deg << "°";
  }
  pan.turn(12.0, 14.0);
  pan.move(grey, moved);
  calibration::PanCompensation fresh(64, 80.0);
  fresh.turn(12.0, 14.0);
  cv::Mat expected(grey.size(), CV_8UC1);
  fresh.move(grey, expected);
  EXPECT_GT(cv::norm(expected, grey, cv::NORM_INF), 0) << "a 2° turn moves the frame";
  EXPECT_EQ(cv::norm(moved, expected, cv::NORM_INF), 0);
}

// The case: the table turning at 30°/s, the thermal frame 60 ms older than the CCD frame,
// a 40° lens on a 640-px CCD: the scene moved f · tan 1.8° = 27.7 px between the two exposures.
TEST(ThermalReuse, MovesAnOlderThermalFrameByTheTablesTurnSinceItsExposure) {
  rt::VirtualClock clock(1'000'000'000);
  RigConfig config = default_rig_config();
  config.sim.width = 640;
  config.sim.height = 480;
  config.sim.hfov_deg = 40.0;
  config.sim.thermal_fps = 50.0;  // frames every 20 ms: one 60 ms before a CCD frame, one with it
  SimulatedRig sim(clock, config);
  sim.home();
  CaptureThread ccd(sim.ccd(), CaptureBand::visible);
  CaptureThread thermal(sim.thermal(), CaptureBand::thermal);
  sim.ccd().start();
  sim.thermal().start();
  sim.table().enable();
  sim.table().set_rate(30.0);
  std::map<std::int64_t, CapturedFrame> thermal_frames;  // by exposure time
  std::vector<CapturedFrame> ccd_frames;
  const std::int64_t start_ns = clock.now_ns();
  for (std::int64_t t = start_ns; t < start_ns + 600'000'000; t += 1'000'000) {
    ccd.pump(t);
    thermal.pump(t);
    if (const CapturedFrame* f = ccd.newest(); f != nullptr && ccd.fresh())
      ccd_frames.push_back(kept(*f));
    if (const CapturedFrame* f = thermal.newest(); f != nullptr && thermal.fresh())
      thermal_frames[f->timestamp_ns] = kept(*f);
  }
  ASSERT_NEAR(sim.table().rate_deg_s(), 30.0, 1e-6);
  ThermalReuse reuse(sim.table(), sim.ccd().focal_px(), 20'000'000, 150'000'000, thermal);
  int checked = 0;
  for (const CapturedFrame& v : ccd_frames) {
    if (v.timestamp_ns < start_ns + 300'000'000) continue;  // the table at its rate
    const auto older = thermal_frames.find(v.timestamp_ns - 60'000'000);
    const auto with = thermal_frames.find(v.timestamp_ns);
    if (older == thermal_frames.end() || with == thermal_frames.end()) continue;
    ASSERT_TRUE(v.truth.visible && older->second.truth.visible);
    const ThermalChoice choice = reuse.choose(v, &older->second);
    ASSERT_EQ(choice.use, ThermalUse::reused);
    ASSERT_NE(choice.frame, nullptr);
    EXPECT_EQ(choice.age_ns, 60'000'000);
    // The target's box in the thermal frame, against where the one exposed with the CCD frame
    // shows it (the CCD's true box: the two cameras are twins here).
    EXPECT_NEAR(box_offset_px(choice.frame->image, with->second.image, v.truth), 0.0, 1.0);
    EXPECT_GT(std::abs(box_offset_px(older->second.image, with->second.image, v.truth)), 25.0)
        << "the thermal frame as exposed";
    // And the whole frame: the moved one lies on the one exposed with the CCD frame.
    EXPECT_NEAR(std::abs(offset_px(older->second.image, with->second.image)), 27.7, 1.5);
    EXPECT_NEAR(offset_px(choice.frame->image, with->second.image), 0.0, 0.5);
    EXPECT_NEAR(choice.shift_px, -27.7, 0.5);
    ++checked;
  }
  EXPECT_GE(checked, 2);
}

// A thermal camera that stops: once its last frame is older than the limit, the CCD frames are
// tracked on their own and the thermal band has no weight, where it had some before.
TEST(ThermalReuse, AThermalFrameTooOldGivesTheThermalBandNoWeight) {
  rt::VirtualClock clock(1'000'000'000);
  SimulatedRig sim(clock, Bench::small());
  sim.home();
  CaptureThread visible(sim.ccd(), CaptureBand::visible);
  CaptureThread thermal(sim.thermal(), CaptureBand::thermal);
  sgt::SgtTracker tracker;
  drivers::ServoConfig servo_config;
  servo_config.focal_px = sim.ccd().focal_px();
  drivers::AxisServo servo(servo_config);
  sim.ccd().start();
  sim.thermal().start();
  RigLoop loop(sim.simulator(), visible, thermal, tracker, sim.table(), servo, {});
  loop.pump_cameras_in_loop(true);
  const auto run = [&](int n) {
    std::vector<CycleRecord> out;
    CycleRecord r;
    for (int k = 0; k < n; ++k) {
      loop.cycle();
      while (loop.records().pop(r)) out.push_back(r);
    }
    return out;
  };
  const CycleRecord before = run(20).back();
  ASSERT_EQ(before.thermal, ThermalUse::paired);
  EXPECT_GT(before.infrared_weight, 0.1);
  sim.thermal().stop();
  int too_old = 0;
  for (const CycleRecord& r : run(15)) {  // half a second, within the stall limit
    if (r.thermal != ThermalUse::too_old) continue;
    ++too_old;
    EXPECT_TRUE(r.tracked) << "cycle " << r.cycle;
    EXPECT_FALSE(r.paired);
    EXPECT_GT(r.thermal_age_ns, RigLoopConfig{}.skew_ns);  // the limit for a camera this fast
    EXPECT_EQ(r.infrared_weight, 0.0) << "cycle " << r.cycle;
    EXPECT_GT(r.visible_weight, 0.0);
  }
  EXPECT_GE(too_old, 13);  // all but the first 20 ms
}

// The table's angle history keeps its last 4,096 steps for certain (92° at 44.4 steps/°): a
// thermal frame exposed before them cannot be moved for the turn, and is not used.
TEST(ThermalReuse, AFrameFromBeforeTheAngleHistoryIsNotUsed) {
  rt::VirtualClock clock(1'000'000'000);
  SimulatedRig sim(clock, Bench::small());
  sim.home();
  CaptureThread thermal(sim.thermal(), CaptureBand::thermal);
  sim.table().enable();
  sim.table().set_rate(60.0);
  const std::int64_t start_ns = clock.now_ns();
  const double start_deg = sim.table().angle_deg();
  sim.simulator().advance_to(start_ns + 2'500'000'000);  // 150°, 6,660 steps
  ASSERT_GT(sim.table().angle_deg() - start_deg, 100.0);
  CapturedFrame ccd;
  ccd.timestamp_ns = clock.now_ns();
  CapturedFrame old = ccd;
  old.image = cv::Mat(thermal.frame_size(), CV_8UC1, cv::Scalar(7));
  ThermalReuse reuse(sim.table(), sim.ccd().focal_px(), 20'000'000, 10'000'000'000, thermal);
  old.timestamp_ns = ccd.timestamp_ns - 500'000'000;  // 30° ago: within the history
  EXPECT_EQ(reuse.choose(ccd, &old).use, ThermalUse::reused);
  old.timestamp_ns = ccd.timestamp_ns - 2'400'000'000;  // 144° ago: before it
  const ThermalChoice choice = reuse.choose(ccd, &old);
  EXPECT_EQ(choice.use, ThermalUse::uncompensated);
  EXPECT_EQ(choice.frame, nullptr);
}

}  // namespace
}  // namespace rgbt::app
