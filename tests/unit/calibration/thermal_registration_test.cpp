// Registering thermal frames of another size and lens onto the CCD's grid: rendered hot targets
// land where a known homography puts them, and a homography is fitted back from target positions.
#include "calibration/thermal_registration.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "calibration/alignment_model.h"

namespace rgbt::calibration {
namespace {

const cv::Size ccd{640, 480};

// A round hot target (a Gaussian of `sigma` thermal pixels, near the full 16-bit scale so the
// rounding of counts is far below the centroid's tolerance) at `centre` in a thermal frame.
cv::Mat hot_target(cv::Size size, const Eigen::Vector2d& centre, double sigma) {
  cv::Mat frame(size, CV_16UC1);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const double r2 = (Eigen::Vector2d(x, y) - centre).squaredNorm();
      frame.at<std::uint16_t>(y, x) =
          static_cast<std::uint16_t>(std::lround(60000.0 * std::exp(-r2 / (2 * sigma * sigma))));
    }
  return frame;
}

// The intensity-weighted centre of the registered frame within `radius` of `near`.
Eigen::Vector2d centroid(const cv::Mat& frame, const Eigen::Vector2d& near, int radius) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double mass = 0.0;
  const auto cx = static_cast<int>(std::lround(near.x()));
  const auto cy = static_cast<int>(std::lround(near.y()));
  for (int y = std::max(0, cy - radius); y <= std::min(frame.rows - 1, cy + radius); ++y)
    for (int x = std::max(0, cx - radius); x <= std::min(frame.cols - 1, cx + radius); ++x) {
      const double v = frame.at<std::uint16_t>(y, x);
      sum += v * Eigen::Vector2d(x, y);
      mass += v;
    }
  return sum / mass;
}

// A thermal lens beside the CCD's: `scale` CCD pixels per thermal pixel about the frames'
// centres, a small roll, a few pixels of offset and a tilt of the thermal sensor (the
// perspective terms: the scale changes by 1% across the width and 0.6% down the height, about
// half a degree of tilt behind a Lepton's 57° lens, such as a hand-mounted core has).
AlignmentModel lens_pair(cv::Size thermal, double scale) {
  const double roll = 0.6 * M_PI / 180.0;
  AlignmentModel m;
  m.kind = AlignmentKind::homography;
  m.matrix << scale * std::cos(roll), -scale * std::sin(roll), 0.0, scale * std::sin(roll),
      scale * std::cos(roll), 0.0;
  m.perspective << 0.01 / thermal.width, -0.006 / thermal.height;
  // The thermal frame's centre onto the CCD's, 4 px right and 3 px up of it.
  const Eigen::Vector2d centre(0.5 * (thermal.width - 1), 0.5 * (thermal.height - 1));
  const Eigen::Vector2d lands = m.map(centre);
  m.matrix.col(2) =
      (Eigen::Vector2d(0.5 * (ccd.width - 1) + 4.0, 0.5 * (ccd.height - 1) - 3.0) - lands) *
      (m.perspective.dot(centre) + 1.0);
  return m;
}

Eigen::Vector2d thermal_position(const AlignmentModel& m, const Eigen::Vector2d& on_ccd) {
  const Eigen::Vector3d h = m.homography().inverse() * Eigen::Vector3d(on_ccd.x(), on_ccd.y(), 1);
  return h.head<2>() / h.z();
}

// Where a target rendered at each CCD position lands after registration, against the truth.
void expect_registered(cv::Size thermal, double scale) {
  const AlignmentModel model = lens_pair(thermal, scale);
  const ThermalRegistration registration(model, thermal, ccd);
  cv::Mat registered(ccd, CV_16UC1);
  // Two thermal pixels wide: a Lepton's view of a collimator's pinhole blurred by its f/1.1 lens.
  const double sigma = 2.0;
  const auto radius = static_cast<int>(std::ceil(4.0 * sigma * scale));
  struct Spot {
    Eigen::Vector2d on_ccd;
    double tolerance_px;
  };
  const std::vector<Spot> spots = {{{319.5, 239.5}, 0.1},
                                   {{40, 40}, 0.3},
                                   {{600, 40}, 0.3},
                                   {{40, 440}, 0.3},
                                   {{600, 440}, 0.3}};
  double worst_corner_px = 0.0;
  for (const Spot& spot : spots) {
    const Eigen::Vector2d source = thermal_position(model, spot.on_ccd);
    registration.apply(hot_target(thermal, source, sigma), registered);
    const Eigen::Vector2d seen = centroid(registered, spot.on_ccd, radius);
    const double error_px = (seen - spot.on_ccd).norm();
    EXPECT_LT(error_px, spot.tolerance_px)
        << thermal.width << "x" << thermal.height << " target at (" << spot.on_ccd.transpose()
        << ") registered at (" << seen.transpose() << ")";
    if (&spot == &spots.front())
      std::printf("%dx%d onto 640x480: centre %.3f px", thermal.width, thermal.height, error_px);
    else
      worst_corner_px = std::max(worst_corner_px, error_px);
  }
  std::printf(", worst corner %.3f px\n", worst_corner_px);
}

TEST(ThermalRegistration, PutsALepton160x120FrameOntoA640x480CcdGrid) {
  expect_registered({160, 120}, 4.0);
}

// A 640x512 core behind a narrower lens than the CCD's: 1.1 CCD pixels per thermal pixel.
TEST(ThermalRegistration, PutsA640x512FrameOfANarrowerLensOntoA640x480CcdGrid) {
  expect_registered({640, 512}, 1.1);
}

TEST(ThermalRegistration, LeavesWhatTheThermalCameraDidNotSeeAtZero) {
  const AlignmentModel model = lens_pair({160, 120}, 2.0);  // covers 320x240 of the CCD
  cv::Mat registered(ccd, CV_8UC1);
  ThermalRegistration(model, {160, 120}, ccd)
      .apply(cv::Mat(120, 160, CV_8UC1, cv::Scalar(9)), registered);
  EXPECT_EQ(registered.at<std::uint8_t>(240, 320), 9);
  EXPECT_EQ(registered.at<std::uint8_t>(10, 10), 0);
  cv::Mat thermal_sized(120, 160, CV_8UC1);
  EXPECT_THROW(ThermalRegistration(model, {160, 120}, ccd)
                   .apply(cv::Mat(120, 160, CV_8UC1, cv::Scalar(9)), thermal_sized),
               std::invalid_argument);
}

TEST(AlignmentFit, RecoversAHomographyFromTargetPositionsAcrossTheField) {
  const AlignmentModel truth = lens_pair({160, 120}, 4.0);
  std::vector<TargetPair> points;
  for (int row = 0; row < 3; ++row)
    for (int column = 0; column < 4; ++column) {
      const Eigen::Vector2d infrared(20.0 + 40.0 * column, 20.0 + 40.0 * row);
      points.push_back({infrared, truth.map(infrared)});
    }
  const AlignmentFit fit = fit_alignment(points, AlignmentKind::homography);
  EXPECT_LT(fit.rms_px, 1e-6);
  EXPECT_NEAR(fit.model.scale(), truth.scale(), 1e-6 * truth.scale());
  for (const Eigen::Vector2d& corner : {Eigen::Vector2d(0, 0), Eigen::Vector2d(159, 119)})
    EXPECT_LT((fit.model.map(corner) - truth.map(corner)).norm(), 1e-6);
  // An affine map cannot follow the tilt: its corners are off by more than the tolerance above.
  const AlignmentFit affine = fit_alignment(points, AlignmentKind::affine);
  EXPECT_GT(affine.rms_px, 0.3);
  const std::vector<TargetPair> line(points.begin(), points.begin() + 4);  // one row
  EXPECT_THROW(fit_alignment(line, AlignmentKind::homography), std::invalid_argument);
}

}  // namespace
}  // namespace rgbt::calibration
