// Fitting the IR → RGB map: a weighted linear least-squares problem per kind, reweighted by
// Huber's rule from the residuals' robust spread.
#include "calibration/alignment_model.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace rgbt::calibration {
namespace {

using Design = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic>;

std::size_t parameters(AlignmentKind kind) {
  switch (kind) {
    case AlignmentKind::translation:
      return 2;
    case AlignmentKind::similarity:
      return 4;
    case AlignmentKind::affine:
      return 6;
    case AlignmentKind::homography:
      return 8;
  }
  return 0;
}

// The two rows (x, then y) that a point adds to the design matrix. A homography's are the
// linearised x' (g x + h y + 1) = a x + b y + c, so they need the visible position `v` too.
void design_rows(AlignmentKind kind, const Eigen::Vector2d& p, const Eigen::Vector2d& v, Design& a,
                 Eigen::Index row) {
  a.row(row).setZero();
  a.row(row + 1).setZero();
  switch (kind) {
    case AlignmentKind::translation:
      a(row, 0) = 1.0;
      a(row + 1, 1) = 1.0;
      break;
    case AlignmentKind::similarity:  // x' = a x − b y + tx, y' = b x + a y + ty
      a.row(row) << p.x(), -p.y(), 1.0, 0.0;
      a.row(row + 1) << p.y(), p.x(), 0.0, 1.0;
      break;
    case AlignmentKind::affine:
      a.row(row) << p.x(), p.y(), 1.0, 0.0, 0.0, 0.0;
      a.row(row + 1) << 0.0, 0.0, 0.0, p.x(), p.y(), 1.0;
      break;
    case AlignmentKind::homography:
      a.row(row) << p.x(), p.y(), 1.0, 0.0, 0.0, 0.0, -p.x() * v.x(), -p.y() * v.x();
      a.row(row + 1) << 0.0, 0.0, 0.0, p.x(), p.y(), 1.0, -p.x() * v.y(), -p.y() * v.y();
      break;
  }
}

// Translation's unknowns are an offset from the identity; the others' are the whole map.
Eigen::Vector2d design_target(AlignmentKind kind, const TargetPair& p) {
  return kind == AlignmentKind::translation ? Eigen::Vector2d(p.visible - p.infrared) : p.visible;
}

AlignmentModel model_from(AlignmentKind kind, const Eigen::VectorXd& q) {
  AlignmentModel m;
  m.kind = kind;
  switch (kind) {
    case AlignmentKind::translation:
      m.matrix << 1.0, 0.0, q(0), 0.0, 1.0, q(1);
      break;
    case AlignmentKind::similarity:
      m.matrix << q(0), -q(1), q(2), q(1), q(0), q(3);
      break;
    case AlignmentKind::affine:
      m.matrix << q(0), q(1), q(2), q(3), q(4), q(5);
      break;
    case AlignmentKind::homography:
      m.matrix << q(0), q(1), q(2), q(3), q(4), q(5);
      m.perspective << q(6), q(7);
      break;
  }
  return m;
}

[[noreturn]] void cannot_fix(AlignmentKind kind) {
  if (kind == AlignmentKind::homography)
    throw std::invalid_argument(
        "the target positions cannot fix a homography: it needs four, no three of them on a line "
        "(sweep the target across rows and columns, or fit an affine map)");
  if (kind == AlignmentKind::affine)
    throw std::invalid_argument(
        "the target positions lie on one line: an affine fit needs three not on a line (a "
        "pan-only sweep keeps the target on one row; fit a similarity instead)");
  throw std::invalid_argument(
      "the target positions coincide: a similarity fit needs two distinct positions");
}

Eigen::VectorXd solve_weighted(std::span<const TargetPair> points, AlignmentKind kind,
                               const std::vector<double>& weights) {
  const auto n = static_cast<Eigen::Index>(points.size());
  Design a(2 * n, static_cast<Eigen::Index>(parameters(kind)));
  Eigen::VectorXd b(2 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const TargetPair& p = points[static_cast<std::size_t>(i)];
    design_rows(kind, p.infrared, p.visible, a, 2 * i);
    b.segment<2>(2 * i) = design_target(kind, p);
    const double w = std::sqrt(weights[static_cast<std::size_t>(i)]);
    a.middleRows(2 * i, 2) *= w;
    b.segment<2>(2 * i) *= w;
  }
  // Columns scaled to unit length, so the rank test does not depend on the image's size.
  const Eigen::VectorXd norms = a.colwise().norm().transpose().cwiseMax(1e-12);
  const Design scaled = a * norms.cwiseInverse().asDiagonal();
  const Eigen::JacobiSVD<Design> svd(scaled, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  if (s(s.size() - 1) < 1e-6 * s(0)) cannot_fix(kind);
  return svd.solve(b).cwiseQuotient(norms);
}

double median(std::vector<double> values) {
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

}  // namespace

std::string_view to_string(AlignmentKind kind) {
  switch (kind) {
    case AlignmentKind::translation:
      return "translation";
    case AlignmentKind::similarity:
      return "similarity";
    case AlignmentKind::affine:
      return "affine";
    case AlignmentKind::homography:
      return "homography";
  }
  return "?";
}

AlignmentKind alignment_kind_named(std::string_view name) {
  for (const AlignmentKind kind : {AlignmentKind::translation, AlignmentKind::similarity,
                                   AlignmentKind::affine, AlignmentKind::homography})
    if (name == to_string(kind)) return kind;
  throw std::invalid_argument("\"" + std::string(name) +
                              "\" is not translation, similarity, affine or homography");
}

double AlignmentModel::scale() const {
  return std::sqrt(std::abs(matrix.leftCols<2>().determinant()));
}

AlignmentModel lens_alignment(int ccd_width, int ccd_height, double ccd_focal_px, int thermal_width,
                              int thermal_height, double thermal_focal_px) {
  const double scale = ccd_focal_px / thermal_focal_px;
  AlignmentModel m;
  m.kind = scale == 1.0 ? AlignmentKind::translation : AlignmentKind::similarity;
  // Pixel centres at whole coordinates: a frame's centre is at (width − 1) / 2.
  m.matrix << scale, 0.0, (ccd_width - 1) / 2.0 - scale * (thermal_width - 1) / 2.0, 0.0, scale,
      (ccd_height - 1) / 2.0 - scale * (thermal_height - 1) / 2.0;
  return m;
}

std::string implausibility(const AlignmentModel& model, int width, int height) {
  if (!model.matrix.allFinite() || !model.perspective.allFinite()) return "a number is not finite";
  const Eigen::Matrix2d linear = model.matrix.leftCols<2>();
  // The scales along the map's two principal directions.
  const Eigen::Vector2d scales = Eigen::JacobiSVD<Eigen::Matrix2d>(linear).singularValues();
  if (scales(1) == 0.0 || std::abs(linear.determinant()) < 1e-12)
    return "singular: it folds the thermal image onto a line";
  for (const double scale : {scales(0), scales(1)}) {
    if (scale < min_plausible_scale || scale > max_plausible_scale) {
      char text[200];
      std::snprintf(text, sizeof text,
                    "a scale of %g lies outside [%g, %g]: a pixel of either camera covers between "
                    "a hundredth and a hundred of the other's",
                    scale, min_plausible_scale, max_plausible_scale);
      return text;
    }
  }
  // The thermal image's origin lands within a frame's reach of the CCD's, whatever the scale.
  if (std::abs(model.dx()) > 2.0 * width || std::abs(model.dy()) > 2.0 * height)
    return "an offset of more than two " + std::to_string(width) + "x" + std::to_string(height) +
           " frames";
  return {};
}

std::size_t points_needed(AlignmentKind kind) { return parameters(kind) / 2; }

AlignmentFit fit_alignment(std::span<const TargetPair> points, AlignmentKind kind) {
  if (points.size() < points_needed(kind))
    throw std::invalid_argument("a " + std::string(to_string(kind)) + " fit needs " +
                                std::to_string(points_needed(kind)) + " target positions, got " +
                                std::to_string(points.size()));
  AlignmentFit fit;
  fit.weights.assign(points.size(), 1.0);
  fit.residuals_px.resize(points.size());
  // A floor on Huber's threshold: residuals this small are the detector's own noise.
  constexpr double noise_floor_px = 0.05;
  for (int iteration = 0; iteration < 50; ++iteration) {
    fit.model = model_from(kind, solve_weighted(points, kind, fit.weights));
    for (std::size_t i = 0; i < points.size(); ++i)
      fit.residuals_px[i] = (fit.model.map(points[i].infrared) - points[i].visible).norm();
    const double threshold = std::max(noise_floor_px, 1.345 * 1.4826 * median(fit.residuals_px));
    double change = 0.0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double w = fit.residuals_px[i] <= threshold ? 1.0 : threshold / fit.residuals_px[i];
      change = std::max(change, std::abs(w - fit.weights[i]));
      fit.weights[i] = w;
    }
    if (change < 1e-6) break;
  }
  double square = 0.0;
  for (const double r : fit.residuals_px) square += r * r;
  fit.rms_px = std::sqrt(square / static_cast<double>(points.size()));
  return fit;
}

}  // namespace rgbt::calibration
