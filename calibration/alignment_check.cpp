// The start-up checks on a stored calibration, each problem said with the values behind it.
#include "calibration/alignment_check.h"

#include <cstdio>

namespace rgbt::calibration {
namespace {

std::string size_text(int width, int height) {
  return std::to_string(width) + "x" + std::to_string(height);
}

}  // namespace

std::string offset_text(const Eigen::Vector2d& offset) {
  char text[64];
  std::snprintf(text, sizeof text, "(%+.2f, %+.2f) px", offset.x(), offset.y());
  return text;
}

CheckOutcome check_calibration(const Calibration& stored, const std::string& visible_camera,
                               const std::string& infrared_camera, const CameraSizes& sizes,
                               std::int64_t now_s, const CalibrationPolicy& policy) {
  CheckOutcome outcome;
  if (stored.visible_camera != visible_camera)
    outcome.problems.push_back("made for CCD camera \"" + stored.visible_camera +
                               "\", but this one is \"" + visible_camera + "\"");
  if (stored.infrared_camera != infrared_camera)
    outcome.problems.push_back("made for thermal camera \"" + stored.infrared_camera +
                               "\", but this one is \"" + infrared_camera + "\"");
  if (stored.width != sizes.width || stored.height != sizes.height)
    outcome.problems.push_back("measured with the CCD at " +
                               size_text(stored.width, stored.height) + ", but it gives " +
                               size_text(sizes.width, sizes.height));
  if (stored.thermal_width != sizes.thermal_width || stored.thermal_height != sizes.thermal_height)
    outcome.problems.push_back("measured with the thermal camera at " +
                               size_text(stored.thermal_width, stored.thermal_height) +
                               ", but it gives " +
                               size_text(sizes.thermal_width, sizes.thermal_height) +
                               ": the map from its pixels onto the CCD's holds for that size only");
  const double age_days = static_cast<double>(now_s - stored.created_s) / 86400.0;
  if (age_days > policy.max_age_days) {
    char text[96];
    std::snprintf(text, sizeof text, "%.0f days old, older than the %.0f days allowed", age_days,
                  policy.max_age_days);
    outcome.problems.emplace_back(text);
  }
  return outcome;
}

CheckOutcome compare_measurement(const Calibration& stored, const TargetPair& seen,
                                 const CalibrationPolicy& policy) {
  CheckOutcome outcome;
  const Eigen::Vector2d predicted = stored.model.map(seen.infrared);
  const double apart = (predicted - seen.visible).norm();
  if (apart > policy.tolerance_px) {
    char text[96];
    std::snprintf(text, sizeof text, "; %.2f px apart, more than the %.2f px allowed", apart,
                  policy.tolerance_px);
    outcome.problems.push_back("alignment moved: stored offset " +
                               offset_text(predicted - seen.infrared) + ", measured now " +
                               offset_text(seen.visible - seen.infrared) + text);
  }
  return outcome;
}

}  // namespace rgbt::calibration
