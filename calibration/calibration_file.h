// The alignment calibration on disk: a YAML file with the IR → RGB map, its per-point residuals,
// when and for which cameras it was measured and by which software; and the JSON summary that
// `calibrate --json` writes.
#pragma once

#include <filesystem>
#include <string>

#include "calibration/alignment_check.h"

namespace rgbt::calibration {

// Written aside and renamed into place, so a reader never sees half a calibration.
void save_calibration(const std::filesystem::path& file, const calibration::Calibration& c);
// Throws std::runtime_error "FILE:LINE: key: what is wrong" for a malformed file, a missing or
// unknown key, or a matrix that does not fit its model.
calibration::Calibration load_calibration(const std::filesystem::path& file);

// The map's matrix as YAML: [[a, b, tx], [c, d, ty]], a homography's with [g, h, 1] after.
std::string matrix_text(const calibration::AlignmentModel& model);

// {"model":…,"dx":…,"dy":…,"matrix":[[…],[…]],"scale":…,"size":[w,h],"thermal_size":[w,h],
//  "rms_px":…,"points":[…]}
std::string calibration_json(const calibration::Calibration& c);

}  // namespace rgbt::calibration
