// The pictures both rooms serve of the two bands, beside the pages: the thermal band blended onto
// the CCD's.
#pragma once

#include <opencv2/core.hpp>

namespace rgbt::op {

// The thermal band's heat map (8-bit grey, on the CCD's grid) laid half over the CCD's picture:
// where the two disagree shows at a glance.
cv::Mat heat_blend(const cv::Mat& visible, const cv::Mat& grey);

}  // namespace rgbt::op
