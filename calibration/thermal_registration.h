// Resampling the thermal frame into the CCD's pixel grid with the calibrated IR → RGB map, into
// a buffer the caller allocated: bilinear, with nothing allocated per frame (OpenCV's warpAffine
// allocates its tiles each call).
#pragma once

#include <opencv2/core.hpp>

#include "calibration/alignment_model.h"

namespace rgbt::calibration {

class ThermalRegistration {
 public:
  explicit ThermalRegistration(const AlignmentModel& model);

  // `src` and `dst`: the same size, CV_8UC1 or CV_16UC1, `dst` allocated; pixels the thermal
  // camera did not see are 0.
  void apply(const cv::Mat& src, cv::Mat& dst) const;

 private:
  template <typename Pixel>
  void resample(const cv::Mat& src, cv::Mat& dst) const;

  Eigen::Matrix<double, 2, 3> rgb_to_ir_;  // where each CCD pixel looks in the thermal frame
};

}  // namespace rgbt::calibration
