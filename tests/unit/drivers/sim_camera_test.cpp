// The simulated rig's cameras: repeatable frames, true boxes where the target is drawn, a warm
// target that vanishes in a thermal crossover, misalignment, dropouts, motion blur, thermal
// gain, and a scene built from real aligned pairs.
#include "drivers/sim/sim_camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <numbers>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "rt/monotonic_clock.h"
#include "tests/unit/test_data.h"

namespace rgbt::drivers::sim {
namespace {

constexpr std::int64_t never = std::numeric_limits<std::int64_t>::max();

SceneConfig one_target(double bearing = 2.0) {
  SceneConfig scene;
  SimTarget target;
  target.path = {{0.0, bearing}};
  target.crossovers = {{1.0, 2.0}};
  scene.targets.push_back(target);
  return scene;
}

PlantConfig plant() {
  PlantConfig p;
  p.steps_per_degree = TurntableMechanics{}.steps_per_degree();
  return p;
}

// The frame in its camera's slot, not copied.
cv::Mat image_of(const CameraFrame& f) {
  const int type = f.format == PixelFormat::y16 ? CV_16UC1 : CV_8UC3;
  return cv::Mat(f.height, f.width, type, const_cast<std::uint8_t*>(f.data), f.stride);
}

// A rig on a virtual clock with one camera of the band; frames come from `grab`.
struct Bench {
  explicit Bench(SimCameraConfig c, SceneConfig scene = one_target())
      : rig(clock, scene, plant()), camera(rig, c) {
    CameraConfig size;
    size.width = 320;
    camera.configure(size);
    camera.start();
  }
  cv::Mat grab() {
    CameraFrame f;
    EXPECT_EQ(camera.next(never, f), NextStatus::frame);
    return image_of(f).clone();
  }
  rt::VirtualClock clock{5'000'000'000};
  Simulator rig;
  SimCamera camera;
};

SimCameraConfig quiet(Band band) {
  SimCameraConfig c;
  c.band = band;
  c.noise = 0.0;
  return c;
}

TEST(SimCamera, RendersTheSameFramesEveryRun) {
  Bench a(SimCameraConfig{});
  Bench b(SimCameraConfig{});
  for (int k = 0; k < 5; ++k) EXPECT_EQ(cv::norm(a.grab(), b.grab(), cv::NORM_INF), 0.0);
  EXPECT_EQ(a.camera.granted().format, PixelFormat::bgr24);
  EXPECT_EQ(a.camera.granted().height, 240);
}

TEST(SimCamera, TheTrueBoxIsWhereTheTargetIsDrawn) {
  SceneConfig empty = one_target();
  empty.targets.front().path = {{0.0, 180.0}};  // behind the rig
  Bench with(quiet(Band::visible));
  Bench without(quiet(Band::visible), empty);
  cv::Mat changed;
  cv::cvtColor(cv::abs(with.grab() - without.grab()), changed, cv::COLOR_BGR2GRAY);
  const cv::Rect drawn = cv::boundingRect(changed > 0);
  const TruthBox truth = with.camera.last_truth();
  ASSERT_TRUE(truth.visible);
  EXPECT_NEAR(drawn.x + 1, truth.x, 1.0);
  EXPECT_NEAR(drawn.width, truth.w, 1.5);
  EXPECT_NEAR(drawn.y + 1, truth.y, 1.0);
  EXPECT_NEAR(drawn.height, truth.h, 1.0);
  EXPECT_FALSE(without.camera.last_truth().visible);
  // Written as RGBT234 stores it: 1-based x,y,w,h, and 0,0,0,0 when out of view.
  const std::filesystem::path file = test::scratch_folder() / "visible.txt";
  with.camera.write_truth(file);
  std::ifstream in(file);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  std::ostringstream expected;
  expected << truth.x << "," << truth.y << "," << truth.w << "," << truth.h;
  EXPECT_EQ(line, expected.str());
  without.camera.write_truth(file);
  std::ifstream absent(file);
  ASSERT_TRUE(std::getline(absent, line));
  EXPECT_EQ(line, "0,0,0,0");
}

double inside_minus_outside(const cv::Mat& counts, const TruthBox& b) {
  const cv::Rect box(static_cast<int>(b.x) + 1, static_cast<int>(b.y) + 1,
                     static_cast<int>(b.w) - 2, static_cast<int>(b.h) - 2);
  const cv::Rect below(box.x, box.y + box.height + 2, box.width, 3);  // the ground at its foot
  return cv::mean(counts(box))[0] - cv::mean(counts(below))[0];
}

TEST(SimCamera, TheTargetIsWarmExceptInAThermalCrossover) {
  Bench bench(quiet(Band::thermal));
  const cv::Mat warm = bench.grab();
  EXPECT_EQ(bench.camera.granted().format, PixelFormat::y16);
  // 12 K above the ground at its foot, at 100 counts a kelvin.
  EXPECT_NEAR(inside_minus_outside(warm, bench.camera.last_truth()), 1200.0, 30.0);
  for (int k = 0; k < 40; ++k) bench.grab();  // into the crossover, 1 to 2 s
  const cv::Mat crossing = bench.grab();
  EXPECT_NEAR(inside_minus_outside(crossing, bench.camera.last_truth()), 0.0, 30.0);
  // Sky at 265 K: 2000 + 100 · 15 counts.
  EXPECT_NEAR(warm.at<std::uint16_t>(2, 10), 3500, 120);
}

TEST(SimCamera, MisalignmentShiftsTheThermalImageAndItsBox) {
  SimCameraConfig shifted = quiet(Band::thermal);
  shifted.misalign_x_px = 5.0;
  Bench aligned(quiet(Band::thermal));
  Bench offset(shifted);
  const cv::Mat a = aligned.grab();
  const cv::Mat b = offset.grab();
  EXPECT_NEAR(offset.camera.last_truth().x - aligned.camera.last_truth().x, 5.0, 0.05);
  const cv::Rect middle(60, 0, 200, a.rows);
  EXPECT_LT(cv::norm(a(middle), b(middle + cv::Point(5, 0)), cv::NORM_L1) / middle.area(), 3.0);
}

TEST(SimCamera, AnOccluderHidesTheTargetInBothBands) {
  SceneConfig scene = one_target();
  scene.occluders.push_back({2.0, 1.0});  // a pole across the target's middle
  for (const Band band : {Band::visible, Band::thermal}) {
    Bench bench(quiet(band), scene);
    const cv::Mat frame = bench.grab();
    const TruthBox truth = bench.camera.last_truth();
    const int middle = static_cast<int>(truth.x + truth.w / 2.0);
    const int row = static_cast<int>(truth.y + truth.h / 2.0);
    if (band == Band::visible) {
      const cv::Vec3b pole = frame.at<cv::Vec3b>(row, middle);
      EXPECT_EQ(pole[0], pole[1]);  // grey, not the target's colours
      EXPECT_LE(pole[0], 80);
    } else {
      EXPECT_NEAR(frame.at<std::uint16_t>(row, middle), 2000 + 100 * 28, 5);  // 278 K
    }
  }
}

TEST(SimCamera, DropsFramesAndSaysSo) {
  SimCameraConfig c;
  c.dropout_probability = 0.2;
  Bench bench(c);
  int after_gap = 0;
  CameraFrame f;
  for (int k = 0; k < 300; ++k) {
    ASSERT_EQ(bench.camera.next(never, f), NextStatus::frame);
    after_gap += (f.flags & frame_flags::after_gap) != 0;
  }
  const double dropped = static_cast<double>(bench.camera.counters().dropped);
  EXPECT_NEAR(dropped / (dropped + 300.0), 0.2, 0.05);
  EXPECT_GT(after_gap, 0);
  EXPECT_EQ(f.sequence, 300 + bench.camera.counters().dropped - 1);
}

double sharpness(const cv::Mat& bgr) {
  cv::Mat grey;
  cv::Mat dx;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  cv::Sobel(grey, dx, CV_32F, 1, 0);
  return cv::mean(cv::abs(dx))[0];
}

TEST(SimCamera, BlursWithTheTablesTurnDuringTheExposure) {
  SimCameraConfig c = quiet(Band::visible);
  c.exposure_s = 0.02;
  Bench bench(c);
  Turntable table(TurntableMechanics{}, bench.rig.gpio());
  bench.rig.attach(&table);
  const double still = sharpness(bench.grab());
  table.enable();
  table.set_rate(50.0);
  for (int k = 0; k < 15; ++k) bench.grab();  // up to speed
  EXPECT_NEAR(table.rate_deg_s(), 50.0, 0.5);
  EXPECT_LT(sharpness(bench.grab()), 0.7 * still);
}

// On the real clock a capture thread can reach a frame after its exposure time; by then the table
// has turned on, and the frame must still show (and its true box say) where the camera pointed
// when it was exposed, for that is the angle the servo pairs the frame with.
TEST(SimCamera, AFrameRenderedLateShowsWhereTheTablePointedAtExposure) {
  rt::Clock& clock = rt::monotonic_clock();
  Simulator rig(clock, one_target(0.0), plant());
  SimCamera camera(rig, quiet(Band::visible));
  CameraConfig size;
  size.width = 320;
  camera.configure(size);
  Turntable table(TurntableMechanics{}, rig.gpio());
  rig.attach(&table);
  table.start_thread(clock, {});
  table.enable();
  table.set_rate(40.0);
  camera.start();
  clock.sleep_until_ns(clock.now_ns() + 400'000'000);  // up to speed, and frames left waiting
  CameraFrame f;
  ASSERT_EQ(camera.next(never, f), NextStatus::frame);
  const double at_exposure = table.angle_at(f.timestamp_ns);
  const double turned_since = table.angle_deg() - at_exposure;
  table.stop_thread();
  ASSERT_GT(turned_since, 1.0) << "the frame was not late enough to tell";
  const TruthBox truth = camera.last_truth();
  ASSERT_TRUE(truth.visible);
  const double expected_centre =
      160.0 - camera.focal_px() * std::tan(at_exposure * std::numbers::pi / 180.0);
  EXPECT_NEAR(truth.x - 1.0 + truth.w / 2.0, expected_centre, 1.0);
}

// A frame exposed while the table turned but rendered after it stopped is smeared by that turn:
// softer than its twin from a camera with no exposure time, rendered as late. At 5 fps the
// cameras' three slots hold the last 600 ms, in which the table speeds up and stops.
TEST(SimCamera, AFrameRenderedLateIsBlurredByTheTurnDuringItsExposure) {
  rt::VirtualClock clock{5'000'000'000};
  Simulator rig(clock, one_target(0.0), plant());
  SimCameraConfig exposed = quiet(Band::visible);
  exposed.exposure_s = 0.02;
  SimCameraConfig instant = exposed;
  instant.exposure_s = 0.0;
  SimCamera blurred(rig, exposed);
  SimCamera sharp(rig, instant);
  CameraConfig slow;
  slow.width = 320;
  slow.fps = 5;
  blurred.configure(slow);
  sharp.configure(slow);
  Turntable table(TurntableMechanics{}, rig.gpio());
  rig.attach(&table);
  blurred.start();
  sharp.start();
  table.enable();
  table.set_rate(50.0);
  const std::int64_t at_speed = clock.now_ns() + 250'000'000;  // 240°/s² takes 208 ms
  const std::int64_t stopping = at_speed + 200'000'000;
  rig.advance_to(stopping);
  table.set_rate(0.0);
  rig.advance_to(stopping + 300'000'000);
  const double rate_when_rendered = table.rate_deg_s();
  CameraFrame f;
  CameraFrame g;
  do {
    ASSERT_EQ(blurred.next(never, f), NextStatus::frame);
    ASSERT_EQ(sharp.next(never, g), NextStatus::frame);
  } while (f.timestamp_ns < at_speed);
  ASSERT_EQ(rate_when_rendered, 0.0) << "the table had not stopped before the frame was rendered";
  ASSERT_LT(f.timestamp_ns, stopping) << "no frame exposed at full speed was left to render";
  ASSERT_EQ(f.sequence, g.sequence);
  EXPECT_LT(sharpness(image_of(f)), 0.95 * sharpness(image_of(g)));  // 0.87 here
}

TEST(SimScene, BuildsFromRealAlignedPairs) {
  RGBT_REQUIRE_SHARED_DATA(roadscene, "roadscene");
  SceneConfig config;
  config.pairs_folder = roadscene.string();
  const Scene scene(config);
  EXPECT_EQ(scene.visible().cols, 2880);
  EXPECT_EQ(scene.temperature().size(), scene.visible().size());
  cv::Scalar mean;
  cv::Scalar spread;
  cv::meanStdDev(scene.temperature(), mean, spread);
  EXPECT_GT(spread[0], 3.0);  // real thermal structure, 260–311 K
  config.pairs_folder = (roadscene / "absent").string();
  EXPECT_THROW(Scene{config}, std::runtime_error);
}

}  // namespace
}  // namespace rgbt::drivers::sim
