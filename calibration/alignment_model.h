// The alignment of the thermal camera to the CCD: a map from infrared pixels to visible pixels
// (a translation, a similarity, an affine transform or a homography), whatever the two cameras'
// sizes, fitted by robust least squares to the collimator target's positions in both bands.
#pragma once

#include <Eigen/Core>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace rgbt::calibration {

// A homography is for a rig whose lenses differ in distortion-free projection enough that an
// affine map leaves the corners out: x' = (m·[x, y, 1]) / (p·[x, y] + 1).
enum class AlignmentKind { translation, similarity, affine, homography };

std::string_view to_string(AlignmentKind kind);
// Throws std::invalid_argument for a name that is none of the four.
AlignmentKind alignment_kind_named(std::string_view name);

struct AlignmentModel {
  AlignmentKind kind = AlignmentKind::translation;
  Eigen::Matrix<double, 2, 3> matrix = Eigen::Matrix<double, 2, 3>::Identity();  // IR → RGB
  Eigen::RowVector2d perspective = Eigen::RowVector2d::Zero();  // a homography's last row

  Eigen::Vector2d map(const Eigen::Vector2d& infrared) const {
    return (matrix.leftCols<2>() * infrared + matrix.col(2)) / (perspective.dot(infrared) + 1.0);
  }
  // The whole map as a 3 × 3 homography, whatever its kind.
  Eigen::Matrix3d homography() const {
    Eigen::Matrix3d h;
    h.topRows<2>() = matrix;
    h.bottomRows<1>() << perspective, 1.0;
    return h;
  }
  // How many CCD pixels one thermal pixel spans at the thermal image's origin: the geometric mean
  // of the two principal scales (the ratio of the two lenses' focal lengths in pixels).
  double scale() const;
  double dx() const { return matrix(0, 2); }
  double dy() const { return matrix(1, 2); }
};

// The collimator target seen by both cameras at one turntable angle.
struct TargetPair {
  Eigen::Vector2d infrared;
  Eigen::Vector2d visible;
};

struct AlignmentFit {
  AlignmentModel model;
  std::vector<double> residuals_px;  // per point: |map(infrared) − visible|
  std::vector<double> weights;       // the robust weight each point ended with (1: full)
  double rms_px = 0.0;               // over every point
};

// A pixel of either camera covers between a hundredth and a hundred of the other's: the widest
// pairing a rig makes (an 80-px microbolometer onto a 4096-px CCD) is 51×.
inline constexpr double min_plausible_scale = 0.01;
inline constexpr double max_plausible_scale = 100.0;

// The map of a thermal camera whose axis is parallel to the CCD's and whose frame's centre
// coincides with the CCD's: the two focal lengths' ratio as the scale about the two centres.
AlignmentModel lens_alignment(int ccd_width, int ccd_height, double ccd_focal_px, int thermal_width,
                              int thermal_height, double thermal_focal_px);

// Why `model` cannot be the alignment of a rig whose CCD frames are `width` × `height`, or empty:
// a number that is not finite, a singular map (it folds the thermal image onto a line), a scale
// outside the plausible range, or an offset of more than two frames.
std::string implausibility(const AlignmentModel& model, int width, int height);

// The fewest target positions each kind needs.
std::size_t points_needed(AlignmentKind kind);

// Huber-weighted least squares, reweighted until the weights settle, so one bad position cannot
// pull the model. Throws std::invalid_argument with the reason for too few points or positions
// that cannot fix the model (an affine fit from collinear points).
AlignmentFit fit_alignment(std::span<const TargetPair> points, AlignmentKind kind);

}  // namespace rgbt::calibration
