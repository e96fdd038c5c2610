// The drift estimator: sub-pixel shifts between a rendered CCD scene and its inverted, noisy
// thermal rendering; frames without structure; bad sizes and settings.
#include "calibration/alignment_estimator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "calibration/drift_monitor.h"
#include "rt/seeded_random.h"
#include "tests/unit/calibration/alignment_test_support.h"

namespace rgbt::calibration {
namespace {

// A grey scene of rectangles and discs of random brightness on a shaded background, softened
// like a lens would.
cv::Mat render_scene(int width, int height, std::uint64_t seed) {
  rt::SeededRandom random(seed);
  const auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * random.uniform(); };
  cv::Mat scene(height, width, CV_32FC1);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      scene.at<float>(y, x) = static_cast<float>(60.0 + 40.0 * x / width + 30.0 * y / height);
  const int shapes = width * height / 3000;
  for (int i = 0; i < shapes; ++i) {
    const cv::Point centre(static_cast<int>(uniform(0, width)),
                           static_cast<int>(uniform(0, height)));
    const double size = uniform(4, width / 12.0);
    const cv::Scalar brightness(uniform(20, 235));
    if (i % 2 == 0) {
      const cv::Point corner(centre.x + static_cast<int>(size),
                             centre.y + static_cast<int>(uniform(4, size)));
      cv::rectangle(scene, centre, corner, brightness, cv::FILLED, cv::LINE_AA);
    } else {
      cv::circle(scene, centre, static_cast<int>(size / 2), brightness, cv::FILLED, cv::LINE_AA);
    }
  }
  cv::GaussianBlur(scene, scene, cv::Size(), 1.2);
  return scene;
}

// The CCD's view of the scene: 8-bit BGR.
cv::Mat visible_frame(const cv::Mat& scene) {
  cv::Mat grey;
  scene.convertTo(grey, CV_8UC1);
  cv::Mat bgr;
  cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
  return bgr;
}

// The thermal view of the scene: dark where the CCD sees bright, another gain, sensor noise;
// its content sits at p − (dx, dy) for a CCD feature at p.
cv::Mat infrared_frame(const cv::Mat& scene, double dx, double dy, int type, std::uint64_t seed) {
  cv::Mat thermal = translated(scene, -dx, -dy);
  const bool y16 = type == CV_16UC1;
  thermal = (y16 ? 9000.0 : 230.0) - (y16 ? 25.0 : 0.7) * thermal;
  cv::Mat noise(thermal.size(), CV_32FC1);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, y16 ? 40.0 : 2.0);
  thermal += noise;
  cv::Mat out;
  thermal.convertTo(out, type);
  return out;
}

TEST(AlignmentEstimator, RecoversSubPixelShiftAcrossPolarityAndGain) {
  const cv::Mat scene = render_scene(400, 300, 7);
  AlignmentEstimator estimator(config_for(400, 300));
  const double shifts[][2] = {{0.0, 0.0}, {2.3, -1.7}, {-7.6, 5.25}, {11.4, -10.8}, {-0.4, 0.6}};
  std::uint64_t seed = 1;
  for (const auto& [dx, dy] : shifts) {
    for (const int type : {CV_8UC1, CV_16UC1}) {
      const AlignmentShift shift =
          estimator.estimate(visible_frame(scene), infrared_frame(scene, dx, dy, type, seed++));
      ASSERT_TRUE(shift.valid) << shift.reason;
      EXPECT_NEAR(shift.dx, dx, 0.1) << "shift (" << dx << ", " << dy << ")";
      EXPECT_NEAR(shift.dy, dy, 0.1) << "shift (" << dx << ", " << dy << ")";
      EXPECT_GT(shift.confidence, 0.5);
      EXPECT_LE(shift.confidence, 1.0);
    }
  }
}

TEST(AlignmentEstimator, RigConfigurationRecoversShiftAt640x480) {
  const cv::Mat scene = render_scene(640, 480, 11);
  AlignmentEstimator estimator(config_for(640, 480, 2));
  const double shifts[][2] = {{3.6, -2.2}, {-9.3, 7.7}, {0.5, 11.0}};
  std::uint64_t seed = 1;
  for (const auto& [dx, dy] : shifts) {
    const AlignmentShift shift =
        estimator.estimate(visible_frame(scene), infrared_frame(scene, dx, dy, CV_16UC1, seed++));
    ASSERT_TRUE(shift.valid) << shift.reason;
    EXPECT_NEAR(shift.dx, dx, 0.5);
    EXPECT_NEAR(shift.dy, dy, 0.5);
  }
}

// Stage by stage, an estimate keeps nothing of the one before: the rig's size, a BGR frame made
// grey in three row bands and a Y16 one in two, the same pair measured before and after another.
TEST(AlignmentEstimator, AnEstimateDependsOnlyOnItsOwnPair) {
  const cv::Mat scene = render_scene(640, 480, 11);
  const cv::Mat other = render_scene(640, 480, 12);
  AlignmentEstimator estimator(config_for(640, 480));
  const cv::Mat infrared = infrared_frame(scene, 3.6, -2.2, CV_16UC1, 1);
  const AlignmentShift first = estimator.estimate(visible_frame(scene), infrared);
  const AlignmentShift between =
      estimator.estimate(visible_frame(other), infrared_frame(other, -9.3, 7.7, CV_16UC1, 2));
  const AlignmentShift again = estimator.estimate(visible_frame(scene), infrared);
  ASSERT_TRUE(first.valid) << first.reason;
  ASSERT_TRUE(between.valid) << between.reason;
  EXPECT_NEAR(first.dx, 3.6, 0.1);
  EXPECT_NEAR(between.dx, -9.3, 0.1);
  EXPECT_EQ(again.dx, first.dx);
  EXPECT_EQ(again.dy, first.dy);
  EXPECT_EQ(again.confidence, first.confidence);
}

TEST(AlignmentEstimator, StructurelessFramesAreNotValid) {
  AlignmentEstimator estimator(config_for(320, 240));
  const cv::Mat flat_visible(240, 320, CV_8UC3, cv::Scalar(90, 100, 110));
  const cv::Mat flat_infrared(240, 320, CV_16UC1, cv::Scalar(3000));
  const AlignmentShift flat = estimator.estimate(flat_visible, flat_infrared);
  EXPECT_FALSE(flat.valid);
  EXPECT_STRNE(flat.reason, "");
  EXPECT_EQ(flat.confidence, 0.0);

  // Sensor noise alone has edges, but none the two bands share.
  cv::Mat noisy_visible(240, 320, CV_8UC3);
  cv::Mat noisy_infrared(240, 320, CV_8UC1);
  cv::RNG rng(3);
  rng.fill(noisy_visible, cv::RNG::NORMAL, 128.0, 3.0);
  rng.fill(noisy_infrared, cv::RNG::NORMAL, 100.0, 3.0);
  const AlignmentShift noisy = estimator.estimate(noisy_visible, noisy_infrared);
  EXPECT_FALSE(noisy.valid);
  EXPECT_STRNE(noisy.reason, "");
}

TEST(AlignmentEstimator, UnrelatedScenesAreNotValid) {
  AlignmentEstimator estimator(config_for(400, 300));
  const AlignmentShift shift =
      estimator.estimate(visible_frame(render_scene(400, 300, 1)),
                         infrared_frame(render_scene(400, 300, 2), 0.0, 0.0, CV_8UC1, 1));
  EXPECT_FALSE(shift.valid);
  EXPECT_STRNE(shift.reason, "");
}

TEST(AlignmentEstimator, FrameOfAnotherSizeThrowsSayingBothSizes) {
  AlignmentEstimator estimator(config_for(320, 240));
  const cv::Mat visible(240, 320, CV_8UC3, cv::Scalar::all(0));
  const cv::Mat infrared(256, 320, CV_16UC1, cv::Scalar(0));
  try {
    estimator.estimate(visible, infrared);
    FAIL() << "a 320x256 thermal frame was accepted for 320x240";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("320x256"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("320x240"), std::string::npos) << e.what();
  }
  const cv::Mat float_frame(240, 320, CV_32FC1, cv::Scalar(0));
  EXPECT_THROW(estimator.estimate(visible, float_frame), std::invalid_argument);
}

TEST(AlignmentEstimator, BadConfigurationThrowsNamingTheField) {
  const auto message = [](const AlignmentEstimatorConfig& c) -> std::string {
    try {
      AlignmentEstimator estimator(c);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  AlignmentEstimatorConfig c = config_for(640, 480);
  c.width = 0;
  EXPECT_NE(message(c).find("width"), std::string::npos);
  c = config_for(640, 480);
  c.search_px = 0;
  EXPECT_NE(message(c).find("search_px"), std::string::npos);
  c = config_for(640, 480);
  c.decimation = 0;
  EXPECT_NE(message(c).find("decimation"), std::string::npos);
  c = config_for(640, 480);
  c.min_confidence = 1.5;
  EXPECT_NE(message(c).find("min_confidence"), std::string::npos);
  c = config_for(40, 30);
  c.search_px = 12;
  EXPECT_NE(message(c).find("search_px"), std::string::npos);
}

// While the table turns, the scene moves between the two exposures; the monitor must not read
// that as misalignment, and must not wait a whole interval for the next chance either.
TEST(DriftMonitor, DefersWhileTheTableTurnsThenEstimatesOnTheNextCalmCycle) {
  const cv::Mat scene = render_scene(320, 240, 5);
  DriftMonitorConfig c;
  c.estimator = config_for(320, 240);
  c.every = 5;
  c.max_motion_px = 0.1;
  DriftMonitor monitor(c);
  const cv::Mat visible = visible_frame(scene);
  const cv::Mat infrared = infrared_frame(scene, 1.5, -0.5, CV_8UC1, 3);
  ASSERT_TRUE(monitor.due(0));
  EXPECT_FALSE(monitor.due(1));
  monitor.observe(visible, infrared, 0.4);
  EXPECT_EQ(monitor.state().deferred, 1u);
  EXPECT_EQ(monitor.state().estimates, 0u);
  EXPECT_FALSE(monitor.state().known);
  ASSERT_TRUE(monitor.due(1));
  ASSERT_TRUE(monitor.observe(visible, infrared, -0.05));
  // One stage a cycle after the frames are copied: no new estimate falls due until this one has
  // landed, and it lands on its last stage.
  int stages = 1;
  while (monitor.state().estimates == 0) {
    EXPECT_FALSE(monitor.due(static_cast<std::uint64_t>(1 + stages)));
    ASSERT_TRUE(monitor.advance());
    ASSERT_LT(++stages, 40);
  }
  // The frames copied; per band, grey (one part at this size), smoothed, its gradient, its local
  // sums along the rows, then down the columns and divided out, smoothed again; the coarse
  // search; at least one stage of refinement.
  EXPECT_GE(stages, 1 + 2 * 6 + 1 + 1);
  EXPECT_FALSE(monitor.advance());
  EXPECT_EQ(monitor.state().estimates, 1u);
  ASSERT_TRUE(monitor.state().known);
  EXPECT_NEAR(monitor.state().dx, 1.5, 0.1);
  EXPECT_NEAR(monitor.state().dy, -0.5, 0.1);
  EXPECT_TRUE(monitor.state().exceeded);
  EXPECT_FALSE(monitor.due(2));
  EXPECT_TRUE(monitor.due(5));
}

}  // namespace
}  // namespace rgbt::calibration
