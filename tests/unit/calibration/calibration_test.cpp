// Collimator target detection, the alignment fit and the start-up checks, on rendered collimator
// frames whose target positions are known to a fraction of a pixel.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>

#include "calibration/alignment_check.h"
#include "calibration/collimator_target.h"
#include "calibration/thermal_registration.h"

namespace rgbt::calibration {
namespace {

struct Look {
  TargetShape shape = TargetShape::spot;
  double contrast = 150.0;  // in the band's units
  double background = 40.0;
  double blur_sigma = 1.2;  // defocus
  double noise = 2.0;
  double full_scale = 255.0;  // clipping
  double size = 3.0;          // a spot's radius; a cross's half-thickness
  bool dark = false;
  int depth = CV_8U;
};

// How much of the interval [lo, hi] the pixel centred at `centre` covers.
double overlap(double centre, double lo, double hi) {
  return std::max(0.0, std::min(centre + 0.5, hi) - std::max(centre - 0.5, lo));
}

// The share of a pixel the target covers: exact for a cross's two bars, 8× oversampled for a spot.
double coverage_at(double px, double py, const Look& look) {
  constexpr double arm = 30.0;
  const double t = look.size;
  if (look.shape == TargetShape::cross)
    return overlap(px, -t, t) * overlap(py, -arm, arm) +
           overlap(px, -arm, arm) * overlap(py, -t, t) - overlap(px, -t, t) * overlap(py, -t, t);
  if (std::abs(px) > t + 1.0 || std::abs(py) > t + 1.0) return 0.0;  // outside the spot
  constexpr int over = 8;
  int inside = 0;
  for (int j = 0; j < over; ++j)
    for (int i = 0; i < over; ++i) {
      const double x = px + (i + 0.5) / over - 0.5;
      const double y = py + (j + 0.5) / over - 0.5;
      inside += x * x + y * y <= t * t ? 1 : 0;
    }
  return static_cast<double>(inside) / (over * over);
}

// The target defocused, with noise and clipping; a pixel's value is centred on its integer
// coordinates.
cv::Mat render(cv::Point2d centre, const Look& look, std::mt19937& random,
               cv::Size size = {320, 240}) {
  cv::Mat coverage(size, CV_32F);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x)
      coverage.at<float>(y, x) = static_cast<float>(coverage_at(x - centre.x, y - centre.y, look));
  cv::GaussianBlur(coverage, coverage, cv::Size(0, 0), look.blur_sigma);
  std::normal_distribution<double> noise(0.0, look.noise);
  cv::Mat frame(size, look.depth);
  for (int y = 0; y < size.height; ++y)
    for (int x = 0; x < size.width; ++x) {
      const double sign = look.dark ? -1.0 : 1.0;
      const double v =
          look.background + sign * look.contrast * coverage.at<float>(y, x) + noise(random);
      const double clipped = std::clamp(v, 0.0, look.full_scale);
      if (look.depth == CV_8U)
        frame.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(std::lround(clipped));
      else
        frame.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(std::lround(clipped));
    }
  return frame;
}

TargetSpec spec_for(const Look& look) {
  TargetSpec spec;
  spec.shape = look.shape;
  spec.polarity = look.dark ? TargetPolarity::dark : TargetPolarity::bright;
  spec.full_scale = look.full_scale;
  return spec;
}

// The target's position averaged over `frames` rendered frames, as calibrate measures it.
cv::Point2d measured(cv::Point2d centre, const Look& look, std::mt19937& random, int frames = 10,
                     cv::Size size = {320, 240}) {
  std::vector<TargetDetection> seen;
  for (int i = 0; i < frames; ++i) {
    const DetectionResult r = detect_target(render(centre, look, random, size), spec_for(look));
    EXPECT_TRUE(r.found) << r.reason;
    if (r.found) seen.push_back(r.target);
  }
  const AveragedTarget averaged = average_detections(seen);
  return {averaged.x, averaged.y};
}

// The CCD's 8-bit spot and the thermal camera's 14-bit counts, at another gain and noise.
Look thermal_look() {
  Look look;
  look.depth = CV_16U;
  look.background = 3000.0;
  look.contrast = 2500.0;
  look.noise = 40.0;
  look.full_scale = 16383.0;
  look.blur_sigma = 1.8;
  return look;
}

TEST(CollimatorTarget, FindsASpotToAFractionOfAPixel) {
  std::mt19937 random(7);
  for (const cv::Point2d centre : {cv::Point2d(160.0, 120.0), cv::Point2d(101.37, 77.81),
                                   cv::Point2d(230.5, 180.25), cv::Point2d(60.9, 200.1)}) {
    const DetectionResult r = detect_target(render(centre, Look{}, random), spec_for(Look{}));
    ASSERT_TRUE(r.found) << r.reason;
    EXPECT_NEAR(r.target.x, centre.x, 0.05);
    EXPECT_NEAR(r.target.y, centre.y, 0.05);
    EXPECT_GT(r.target.contrast, 20.0);
  }
}

TEST(CollimatorTarget, FindsADarkCrossAndAThermalSpot) {
  std::mt19937 random(8);
  Look cross;
  cross.shape = TargetShape::cross;
  cross.dark = true;
  cross.background = 200.0;
  cross.contrast = 120.0;
  cross.size = 1.5;
  const cv::Point2d centre(143.6, 99.3);
  const cv::Point2d seen = measured(centre, cross, random);
  EXPECT_NEAR(seen.x, centre.x, 0.05);
  EXPECT_NEAR(seen.y, centre.y, 0.05);
  const cv::Point2d hot = measured(centre, thermal_look(), random);
  EXPECT_NEAR(hot.x, centre.x, 0.05);
  EXPECT_NEAR(hot.y, centre.y, 0.05);
}

TEST(CollimatorTarget, ToleratesPartialSaturationButRefusesAClippedTarget) {
  std::mt19937 random(9);
  Look partial;
  partial.contrast = 235.0;  // the spot's centre clips at 255
  partial.size = 4.0;
  const cv::Point2d centre(150.3, 110.7);
  const DetectionResult r = detect_target(render(centre, partial, random), spec_for(partial));
  ASSERT_TRUE(r.found) << r.reason;
  EXPECT_GT(r.target.saturated_fraction, 0.0);
  EXPECT_NEAR(r.target.x, centre.x, 0.05);
  EXPECT_NEAR(r.target.y, centre.y, 0.05);

  Look clipped = partial;
  clipped.contrast = 2000.0;
  clipped.blur_sigma = 0.5;
  const DetectionResult refused = detect_target(render(centre, clipped, random), spec_for(clipped));
  EXPECT_FALSE(refused.found);
  EXPECT_NE(refused.reason.find("saturated"), std::string::npos) << refused.reason;
}

TEST(CollimatorTarget, SaysWhyWhenThereIsNoTargetOrTwo) {
  std::mt19937 random(10);
  Look none;
  none.contrast = 0.0;
  const DetectionResult empty = detect_target(render({160, 120}, none, random), spec_for(none));
  EXPECT_FALSE(empty.found);
  EXPECT_NE(empty.reason.find("no target"), std::string::npos) << empty.reason;

  cv::Mat two = render({80, 120}, Look{}, random);
  cv::max(two, render({240, 100}, Look{}, random), two);
  const DetectionResult both = detect_target(two, spec_for(Look{}));
  EXPECT_FALSE(both.found);
  EXPECT_NE(both.reason.find("2 targets"), std::string::npos) << both.reason;

  const DetectionResult edge = detect_target(render({3.0, 120}, Look{}, random), spec_for(Look{}));
  EXPECT_FALSE(edge.found);
  EXPECT_NE(edge.reason.find("edge"), std::string::npos) << edge.reason;
}

TEST(CollimatorTarget, AveragingRejectsAnOutlyingFrame) {
  std::vector<TargetDetection> seen;
  for (int i = 0; i < 9; ++i)
    seen.push_back({100.0 + 0.01 * (i % 3), 50.0 - 0.01 * (i % 2), 30, 0});
  seen.push_back({104.0, 52.0, 30, 0});  // a torn frame
  const AveragedTarget averaged = average_detections(seen);
  EXPECT_EQ(averaged.frames_used, 9);
  EXPECT_EQ(averaged.frames_rejected, 1);
  EXPECT_NEAR(averaged.x, 100.01, 0.005);
  EXPECT_LT(averaged.spread_px, 0.02);
}

TEST(AlignmentFit, RecoversATranslationFromOneTargetPositionInBothBands) {
  std::mt19937 random(11);
  const cv::Point2d visible(171.42, 96.83);
  const cv::Point2d infrared = visible - cv::Point2d(-2.37, 1.61);  // the thermal camera's offset
  const cv::Point2d v = measured(visible, Look{}, random);
  const cv::Point2d ir = measured(infrared, thermal_look(), random);
  const std::vector<TargetPair> points = {{{ir.x, ir.y}, {v.x, v.y}}};
  const AlignmentFit fit = fit_alignment(points, AlignmentKind::translation);
  EXPECT_NEAR(fit.model.dx(), -2.37, 0.05);
  EXPECT_NEAR(fit.model.dy(), 1.61, 0.05);
  EXPECT_NEAR(fit.rms_px, 0.0, 1e-9);
}

// A small rotation and scale between the bands, seen at five sweep positions.
AlignmentModel true_similarity() {
  AlignmentModel m;
  m.kind = AlignmentKind::similarity;
  const double scale = 1.008;
  const double angle = 0.4 * M_PI / 180.0;
  m.matrix << scale * std::cos(angle), -scale * std::sin(angle), 3.2, scale * std::sin(angle),
      scale * std::cos(angle), -1.7;
  return m;
}

double rms_over_frame(const AlignmentModel& a, const AlignmentModel& b, int width, int height) {
  double square = 0.0;
  int n = 0;
  for (int y = 0; y < height; y += 10)
    for (int x = 0; x < width; x += 10, ++n)
      square += (a.map({x, y}) - b.map({x, y})).squaredNorm();
  return std::sqrt(square / n);
}

TEST(AlignmentFit, RecoversASimilarityFromASweep) {
  std::mt19937 random(12);
  const AlignmentModel truth = true_similarity();
  const Eigen::Matrix2d linear = truth.matrix.leftCols<2>();
  std::vector<TargetPair> points;
  for (const cv::Point2d ir :
       {cv::Point2d(40.3, 60.2), cv::Point2d(280.7, 58.9), cv::Point2d(160.1, 120.4),
        cv::Point2d(45.8, 190.6), cv::Point2d(270.2, 185.3)}) {
    const Eigen::Vector2d v = truth.map({ir.x, ir.y});
    const cv::Point2d seen_ir = measured(ir, thermal_look(), random);
    const cv::Point2d seen_v = measured({v.x(), v.y()}, Look{}, random);
    points.push_back({{seen_ir.x, seen_ir.y}, {seen_v.x, seen_v.y}});
  }
  const AlignmentFit fit = fit_alignment(points, AlignmentKind::similarity);
  EXPECT_LT(rms_over_frame(fit.model, truth, 320, 240), 0.1);
  EXPECT_LT(fit.rms_px, 0.1);
  EXPECT_TRUE(fit.model.matrix.leftCols<2>().isApprox(linear, 1e-3));
}

// A Lepton's 160 × 120 frame behind its 57° lens beside a 640 × 480 CCD at 40°: the collimator's
// spot, seen at a sweep of positions across the field in frames of the two sizes, gives the two
// lenses' scale, 5.97, within 0.2 %.
TEST(AlignmentFit, RecoversTheScaleBetweenFramesOfTwoSizes) {
  std::mt19937 random(13);
  const double ccd_focal = 320.0 / std::tan(20.0 * M_PI / 180.0);
  const double thermal_focal = 80.0 / std::tan(28.5 * M_PI / 180.0);
  const AlignmentModel truth = lens_alignment(640, 480, ccd_focal, 160, 120, thermal_focal);
  ASSERT_NEAR(truth.scale(), 5.97, 0.01);
  Look thermal = thermal_look();
  thermal.size = 1.5;  // the collimator's spot, a few of the thermal camera's pixels across…
  Look ccd;
  ccd.size = thermal.size * truth.scale();  // …and as much of the CCD's field
  ccd.blur_sigma = 2.0;
  std::vector<TargetPair> points;
  // Within the CCD's narrower field: thermal columns 26–133 and rows 20–99.
  for (const cv::Point2d ir :
       {cv::Point2d(38.3, 31.6), cv::Point2d(121.7, 33.1), cv::Point2d(80.4, 60.2),
        cv::Point2d(40.9, 87.3), cv::Point2d(119.2, 88.4)}) {
    const Eigen::Vector2d v = truth.map({ir.x, ir.y});
    const cv::Point2d seen_ir = measured(ir, thermal, random, 4, {160, 120});
    const cv::Point2d seen_v = measured({v.x(), v.y()}, ccd, random, 4, {640, 480});
    points.push_back({{seen_ir.x, seen_ir.y}, {seen_v.x, seen_v.y}});
  }
  const AlignmentFit fit = fit_alignment(points, AlignmentKind::similarity);
  EXPECT_NEAR(fit.model.scale() / truth.scale(), 1.0, 0.002) << fit.model.scale();
  EXPECT_LT(rms_over_frame(fit.model, truth, 160, 120), 0.5);
}

TEST(AlignmentFit, OneBadPositionDoesNotPullTheModel) {
  const AlignmentModel truth = true_similarity();
  std::vector<TargetPair> points;
  for (int i = 0; i < 7; ++i) {
    const Eigen::Vector2d ir(30.0 + 40.0 * i, 50.0 + 25.0 * (i % 3));
    points.push_back({ir, truth.map(ir) + Eigen::Vector2d(0.02 * (i % 2), -0.02 * (i % 3))});
  }
  points[3].visible += Eigen::Vector2d(6.0, -4.0);  // a reflection taken for the target
  const AlignmentFit fit = fit_alignment(points, AlignmentKind::similarity);
  EXPECT_LT(rms_over_frame(fit.model, truth, 320, 240), 0.1);
  EXPECT_LT(fit.weights[3], 0.05);
  EXPECT_GT(fit.residuals_px[3], 6.0);
}

TEST(AlignmentFit, RefusesTooFewOrCollinearPositions) {
  const std::vector<TargetPair> row = {
      {{10, 100}, {12, 101}}, {{100, 100}, {102, 101}}, {{200, 100}, {202, 101}}};
  EXPECT_THROW(fit_alignment(std::span(row).first(1), AlignmentKind::similarity),
               std::invalid_argument);
  try {
    fit_alignment(row, AlignmentKind::affine);
    FAIL() << "an affine fit from one row of positions";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("one line"), std::string::npos) << e.what();
  }
  const AlignmentFit similarity = fit_alignment(row, AlignmentKind::similarity);
  EXPECT_NEAR(similarity.model.dx(), 2.0, 1e-9);
  EXPECT_NEAR(similarity.model.dy(), 1.0, 1e-9);
}

TEST(ThermalRegistration, MovesPixelsByAWholeShiftAndInterpolatesAFraction) {
  cv::Mat thermal(40, 60, CV_16UC1);
  for (int y = 0; y < thermal.rows; ++y)
    for (int x = 0; x < thermal.cols; ++x)
      thermal.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(1000 + 10 * x + 100 * y);
  AlignmentModel shift;  // the thermal camera sees everything 3 px right and 2 px up of the CCD
  shift.matrix(0, 2) = -3.0;
  shift.matrix(1, 2) = 2.0;
  cv::Mat registered(thermal.size(), CV_16UC1);
  ThermalRegistration(shift, {60, 40}, {60, 40}).apply(thermal, registered);
  EXPECT_EQ(registered.at<std::uint16_t>(10, 20), thermal.at<std::uint16_t>(8, 23));
  EXPECT_EQ(registered.at<std::uint16_t>(0, 20), 0);   // above what the thermal camera saw
  EXPECT_EQ(registered.at<std::uint16_t>(10, 58), 0);  // right of it
  shift.matrix(0, 2) = -2.5;
  ThermalRegistration(shift, {60, 40}, {60, 40}).apply(thermal, registered);
  EXPECT_EQ(registered.at<std::uint16_t>(10, 20), thermal.at<std::uint16_t>(8, 22) + 5);

  cv::Mat grey(40, 60, CV_8UC1, cv::Scalar(7));
  cv::Mat same(grey.size(), CV_8UC1);
  ThermalRegistration(AlignmentModel{}, {60, 40}, {60, 40}).apply(grey, same);
  EXPECT_EQ(cv::norm(grey, same, cv::NORM_INF), 0.0);
  cv::Mat wrong(grey.size(), CV_16UC1);
  EXPECT_THROW(ThermalRegistration(AlignmentModel{}, {60, 40}, {60, 40}).apply(grey, wrong),
               std::invalid_argument);
}

Calibration stored_calibration() {
  Calibration c;
  c.model.matrix(0, 2) = 1.4;
  c.model.matrix(1, 2) = -0.6;
  c.visible_camera = "ccd:A";
  c.infrared_camera = "lwir:B";
  c.width = 640;
  c.height = 480;
  c.thermal_width = 640;
  c.thermal_height = 480;
  c.created_s = 1'700'000'000;
  return c;
}

TEST(AlignmentCheck, RefusesOtherCamerasAnotherSizeOrAnOldCalibration) {
  const Calibration c = stored_calibration();
  const CalibrationPolicy policy;
  EXPECT_TRUE(
      check_calibration(c, "ccd:A", "lwir:B", {640, 480, 640, 480}, c.created_s + 86400, policy)
          .passed());
  const CheckOutcome other = check_calibration(c, "ccd:A", "lwir:C", {320, 240, 640, 480},
                                               c.created_s + 200 * 86400, policy);
  ASSERT_EQ(other.problems.size(), 3u);
  EXPECT_NE(other.problems[0].find("lwir:C"), std::string::npos);
  EXPECT_NE(other.problems[1].find("320x240"), std::string::npos);
  EXPECT_NE(other.problems[2].find("200 days"), std::string::npos);
}

// A Lepton's calibration is not a Boson's, though both sit beside the same 640x480 CCD.
TEST(AlignmentCheck, RefusesACalibrationForAnotherThermalSizeNamingBoth) {
  Calibration c = stored_calibration();
  c.thermal_width = 160;
  c.thermal_height = 120;
  const CheckOutcome other =
      check_calibration(c, "ccd:A", "lwir:B", {640, 480, 640, 512}, c.created_s, {});
  ASSERT_EQ(other.problems.size(), 1u);
  EXPECT_NE(other.problems[0].find("thermal camera at 160x120, but it gives 640x512"),
            std::string::npos)
      << other.problems[0];
}

TEST(AlignmentCheck, ComparesANewMeasurementAgainstTheTolerance) {
  const Calibration c = stored_calibration();
  const Eigen::Vector2d infrared(300.0, 200.0);
  const Eigen::Vector2d offset(1.4, -0.6);
  EXPECT_TRUE(
      compare_measurement(c, {infrared, infrared + offset + Eigen::Vector2d(0.6, 0)}, {}).passed());
  const CheckOutcome moved =
      compare_measurement(c, {infrared, infrared + offset + Eigen::Vector2d(1.5, 0)}, {});
  ASSERT_FALSE(moved.passed());
  EXPECT_NE(moved.problems[0].find("(+1.40, -0.60)"), std::string::npos) << moved.problems[0];
  EXPECT_NE(moved.problems[0].find("(+2.90, -0.60)"), std::string::npos) << moved.problems[0];
}

}  // namespace
}  // namespace rgbt::calibration
