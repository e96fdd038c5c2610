// What a calibration holds and the start-up checks on it: made for these cameras, recent enough,
// and, when the collimator is in view again, still agreeing with a new measurement.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "calibration/alignment_model.h"

namespace rgbt::calibration {

// One collimator target position and how well the fitted model meets it.
struct CalibrationPoint {
  TargetPair pair;
  double residual_px = 0.0;
  int frames = 1;          // the detections averaged into it
  double spread_px = 0.0;  // their RMS scatter
  double table_deg = 0.0;  // the turntable's angle, when swept
};

struct Calibration {
  AlignmentModel model;
  double rms_px = 0.0;
  std::vector<CalibrationPoint> points;
  std::int64_t created_s = 0;  // Unix time
  std::string visible_camera;  // the identities the cameras gave when it was measured
  std::string infrared_camera;
  std::string software_version;
  int width = 0;  // the CCD's frame size it was measured at
  int height = 0;
  int thermal_width = 0;  // the thermal camera's
  int thermal_height = 0;
};

struct CalibrationPolicy {
  double tolerance_px = 1.0;    // how far a new measurement may move any pixel of the frame
  double max_age_days = 180.0;  // older calibrations are refused
};

// Every reason a calibration cannot be used; empty when it can.
struct CheckOutcome {
  std::vector<std::string> problems;
  bool passed() const { return problems.empty(); }
};

// "(+1.40, -0.60) px": how the checks' messages give an offset.
std::string offset_text(const Eigen::Vector2d& offset);

// The two cameras' frame sizes, as a calibration is made for them.
struct CameraSizes {
  int width = 0;  // the CCD's
  int height = 0;
  int thermal_width = 0;
  int thermal_height = 0;
};

// Made for these cameras at these frame sizes and not older than the policy allows.
CheckOutcome check_calibration(const Calibration& stored, const std::string& visible_camera,
                               const std::string& infrared_camera, const CameraSizes& sizes,
                               std::int64_t now_s, const CalibrationPolicy& policy);

// The target seen again in both bands against where the stored model maps it: refused when they
// are further apart than the tolerance; the problem gives the stored and the measured offsets.
CheckOutcome compare_measurement(const Calibration& stored, const TargetPair& seen,
                                 const CalibrationPolicy& policy);

}  // namespace rgbt::calibration
