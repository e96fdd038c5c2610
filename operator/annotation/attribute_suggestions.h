// The attributes of the paper's table that its definitions let the boxes and the rig's records
// measure, suggested for a person to tick or not (docs/annotation.md).
#pragma once

#include <cstddef>
#include <filesystem>
#include <map>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "tracker/box.h"

namespace rgbt::op {

// Fast motion: the paper's "motion of the ground truth between two adjacent frames is larger
// than 20 pixels", measured between box centres.
inline constexpr double fast_motion_px = 20.0;
// Scale variation: the paper's "ratio of the first bounding box and the current bounding box is
// out of the range [0.5, 1]", the ratio taken of the boxes' linear sizes sqrt(w·h), first over
// current. The paper's range is one-sided as printed (a box smaller than the first is outside
// it); the suggestion follows the paper and the person decides.
inline constexpr double scale_ratio_low = 0.5;
inline constexpr double scale_ratio_high = 1.0;
// Low resolution: the paper gives no number; UAV123's definition (Mueller et al., 2016) is a box
// of fewer than 400 pixels.
inline constexpr double low_resolution_px = 400.0;

// Low illumination: the paper gives no number either. A box whose mean luma on the CCD is under
// 50 of 255 holds light at about 3% of full scale once the sRGB curve is undone
// ((50/255)^2.2), five stops below white: there a CCD's noise is of the size of the target's
// own contrast, and the frames look dark to a person.
inline constexpr double low_illumination_luma = 50.0;

// The mean luma (0..255) of the CCD's 8-bit BGR picture inside `box` (1-based), the part of it
// in the frame; NaN for a frame without a box.
double box_luma(const cv::Mat& visible, const Box& box);

// box_luma of `box` on the CCD picture in `file`, read only when there is a box (NaN without).
double picture_box_luma(const std::filesystem::path& file, const Box& box);

// Attribute → the first frame (1-based) that shows it, for FM, SV, LR from `boxes` (frames
// without a valid box are skipped), CM from `table_deg`, the turntable's angle per frame (empty
// when the source has no turntable record): the camera moved when the angle changed; and LI from
// `luma`, box_luma per frame (empty when the pictures were not read; NaN where no box is).
std::map<std::string, std::size_t> suggest_attributes(const std::vector<Box>& boxes,
                                                      const std::vector<double>& table_deg,
                                                      const std::vector<double>& luma = {});

}  // namespace rgbt::op
