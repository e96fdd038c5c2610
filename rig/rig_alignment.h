// The rig's alignment through its own cameras and turntable: the collimator target averaged over
// frames at each sweep angle and the fit (`calibrate`), and the start-up check that refuses to
// track on a rig whose stored calibration is missing, stale, for other cameras or moved.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "calibration/alignment_check.h"
#include "calibration/collimator_target.h"
#include "drivers/camera/camera.h"
#include "drivers/turntable/turntable.h"
#include "rig/rig.h"
#include "rig/rig_settings.h"
#include "rt/clock.h"

namespace rgbt::rig {

// One target position from its averaged detections in both bands: as few frames as the band
// with fewer, as much spread as the band with more.
calibration::CalibrationPoint point_from(const calibration::AveragedTarget& visible,
                                         const calibration::AveragedTarget& infrared);

// The target averaged over `settings.frames` frames of both (started) cameras. Throws
// std::runtime_error naming the camera and the detector's reason when most frames show none.
calibration::CalibrationPoint measure_target(drivers::Camera& ccd, drivers::Camera& thermal,
                                             rt::Clock& clock, const CalibrationSettings& settings);

// The frame sizes the two (configured) cameras granted.
calibration::CameraSizes camera_sizes(const drivers::Camera& ccd, const drivers::Camera& thermal);

// The model the settings ask for (or `auto`'s choice for this many positions) fitted to the
// points, whose residuals it fills in; stamped with the cameras, their sizes, now and the version.
calibration::Calibration fit_calibration(std::vector<calibration::CalibrationPoint> points,
                                         const CalibrationSettings& settings,
                                         const std::string& visible_camera,
                                         const std::string& infrared_camera,
                                         const calibration::CameraSizes& sizes);

// Measures at each sweep angle (or where the table is) and fits.
calibration::Calibration calibrate_rig(drivers::Camera& ccd, drivers::Camera& thermal,
                                       drivers::Turntable& table, rt::Clock& clock,
                                       const CalibrationSettings& settings);

struct StartupCheck {
  bool measure = false;  // --check-calibration: measure with the collimator whatever is in view
  bool force = false;    // --force: track even when the check fails, and say so in the session
  std::string config_file;
};

struct AlignmentInForce {
  calibration::AlignmentModel model;  // IR → RGB; the identity when there is no calibration
  std::string session_yaml;           // the `calibration:` block of a session's metadata
};

// Checks the configured calibration before the loop starts. A failure throws std::runtime_error
// with every problem and the command that recalibrates, unless `check.force`.
AlignmentInForce check_alignment_at_start(const RigSettings& config, drivers::Camera& ccd,
                                          drivers::Camera& thermal, rt::Clock& clock,
                                          const StartupCheck& check, const ShowCollimator& show);

}  // namespace rgbt::rig
