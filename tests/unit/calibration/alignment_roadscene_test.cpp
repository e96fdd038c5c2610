// The drift estimator on real pairs: known sub-pixel shifts added to RoadScene's registered
// pairs, read with OpenCV's image codecs (not part of the boards' core build).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "rt/seeded_random.h"
#include "tests/unit/calibration/alignment_test_support.h"
#include "tests/unit/test_data.h"

namespace rgbt::calibration {
namespace {

double percentile(std::vector<double> values, double p) {
  std::sort(values.begin(), values.end());
  const auto rank = static_cast<std::size_t>(p * static_cast<double>(values.size() - 1) + 0.5);
  return values[rank];
}

// The peer the issue names: phase correlation of the two bands' gradient magnitudes, Hann
// windowed, as OpenCV gives it. The shift that carries the infrared map onto the visible one.
cv::Mat gradient_magnitude(const cv::Mat& image) {
  cv::Mat grey = image;
  if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  cv::Mat gx;
  cv::Mat gy;
  cv::Sobel(grey, gx, CV_64F, 1, 0);
  cv::Sobel(grey, gy, CV_64F, 0, 1);
  cv::Mat magnitude;
  cv::magnitude(gx, gy, magnitude);
  return magnitude;
}

cv::Point2d phase_correlation_shift(const cv::Mat& visible, const cv::Mat& infrared) {
  cv::Mat window;
  cv::createHanningWindow(window, visible.size(), CV_64F);
  return cv::phaseCorrelate(gradient_magnitude(infrared), gradient_magnitude(visible), window);
}

// The pairs' own registration leaves sub-pixel residuals, so what is checked is the change: a
// thermal frame moved by +s must move the estimate by −s. Moved with cubic interpolation, the
// edge pixels repeated (the estimator leaves the search range out at each side).
TEST(AlignmentEstimatorRoadscene, KnownShiftsOfRealPairs) {
  RGBT_REQUIRE_SHARED_DATA(root, "roadscene");
  std::vector<std::filesystem::path> names;
  for (const auto& entry : std::filesystem::directory_iterator(root / "visible"))
    names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  ASSERT_FALSE(names.empty());
  std::vector<double> errors;
  std::vector<double> peer_errors;
  int invalid = 0;
  double lowest_confidence = 1.0;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const cv::Mat visible = cv::imread((root / "visible" / names[i]).string(), cv::IMREAD_COLOR);
    cv::Mat infrared = cv::imread((root / "infrared" / names[i]).string(), cv::IMREAD_GRAYSCALE);
    ASSERT_FALSE(visible.empty() || infrared.empty()) << names[i];
    ASSERT_EQ(visible.size(), infrared.size()) << names[i];
    AlignmentEstimator estimator(config_for(visible.cols, visible.rows));
    const AlignmentShift base = estimator.estimate(visible, infrared);
    const cv::Point2d peer_base = phase_correlation_shift(visible, infrared);
    std::vector<std::array<double, 2>> moves = {{8, 8}, {-8, 8}, {8, -8}, {-8, -8}};
    rt::SeededRandom random(1000 + i);
    for (int k = 0; k < 8; ++k)
      moves.push_back({16 * random.uniform() - 8, 16 * random.uniform() - 8});
    for (const auto& [sx, sy] : moves) {
      const cv::Mat moved = translated(infrared, sx, sy);
      const AlignmentShift shift = estimator.estimate(visible, moved);
      if (!shift.valid) ++invalid;
      lowest_confidence = std::min(lowest_confidence, shift.confidence);
      const double error = std::hypot(shift.dx - base.dx + sx, shift.dy - base.dy + sy);
      errors.push_back(error);
      const cv::Point2d peer = phase_correlation_shift(visible, moved);
      peer_errors.push_back(std::hypot(peer.x - peer_base.x + sx, peer.y - peer_base.y + sy));
      if (error > 0.5)
        std::printf("%s moved (%.2f, %.2f): off by %.2f px (%s)\n", names[i].c_str(), sx, sy, error,
                    shift.reason);
    }
  }
  const auto within = [](const std::vector<double>& e, double limit) {
    return static_cast<double>(
               std::count_if(e.begin(), e.end(), [&](double x) { return x <= limit; })) /
           static_cast<double>(e.size());
  };
  std::printf(
      "roadscene, %zu pairs x 12 shifts: error p50 %.3f px, p95 %.3f px, max %.3f px; "
      "%.1f%% within 0.5 px, %.1f%% beyond 2 px; %d not valid; lowest confidence %.2f\n",
      names.size(), percentile(errors, 0.5), percentile(errors, 0.95),
      *std::max_element(errors.begin(), errors.end()), 100.0 * within(errors, 0.5),
      100.0 * (1.0 - within(errors, 2.0)), invalid, lowest_confidence);
  std::printf(
      "the same trials by phase correlation of gradient magnitudes: error p50 %.3f px, p95 %.3f "
      "px; %.1f%% within 0.5 px, %.1f%% beyond 2 px\n",
      percentile(peer_errors, 0.5), percentile(peer_errors, 0.95), 100.0 * within(peer_errors, 0.5),
      100.0 * (1.0 - within(peer_errors, 2.0)));
  EXPECT_GE(within(errors, 0.5), 0.95);
  EXPECT_EQ(within(errors, 2.0), 1.0) << "gross failures";
  EXPECT_GT(within(errors, 0.5), within(peer_errors, 0.5));
}

}  // namespace
}  // namespace rgbt::calibration
