// Resampling the thermal frame (its own size) into the CCD's pixel grid (the CCD's size) with the
// calibrated IR → RGB map, into a buffer the caller allocated: bilinear, from a per-pixel table
// built at start-up, so a frame costs four reads and a fixed-point blend per pixel and allocates
// nothing (OpenCV's warpAffine allocates its tiles each call).
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "calibration/alignment_model.h"

namespace rgbt::calibration {

class ThermalRegistration {
 public:
  // `thermal`: the thermal camera's frame size; `ccd`: the CCD's, which registered frames take.
  ThermalRegistration(const AlignmentModel& model, cv::Size thermal, cv::Size ccd);

  // `src`: the thermal size, `dst`: the CCD size and allocated; both continuous and of one type,
  // CV_8UC1 or CV_16UC1. Pixels the thermal camera did not see are 0.
  void apply(const cv::Mat& src, cv::Mat& dst) const;

 private:
  // Where one CCD pixel samples the thermal frame: the top-left of its 2 × 2 neighbourhood and
  // the weights of the right and lower neighbours, in 1/256.
  struct Tap {
    std::int32_t offset = -1;  // -1: outside the thermal frame
    std::uint16_t ax = 0;
    std::uint16_t ay = 0;
  };
  template <typename Pixel, typename Wide>
  void resample(const cv::Mat& src, cv::Mat& dst) const;

  cv::Size thermal_;
  cv::Size ccd_;
  std::vector<Tap> taps_;  // one per CCD pixel
};

}  // namespace rgbt::calibration
