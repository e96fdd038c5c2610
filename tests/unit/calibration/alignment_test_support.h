// What the drift estimator's tests share: a frame moved by a sub-pixel shift, and the estimator
// set up for a frame size.
#pragma once

#include <opencv2/imgproc.hpp>

#include "calibration/alignment_estimator.h"

namespace rgbt::calibration {

// `scene` moved by (tx, ty) pixels: cubic interpolation, the edge pixels repeated.
inline cv::Mat translated(const cv::Mat& scene, double tx, double ty) {
  const cv::Mat move = (cv::Mat_<double>(2, 3) << 1, 0, tx, 0, 1, ty);
  cv::Mat out;
  cv::warpAffine(scene, out, move, scene.size(), cv::INTER_CUBIC, cv::BORDER_REPLICATE);
  return out;
}

inline AlignmentEstimatorConfig config_for(int width, int height, int decimation = 1) {
  AlignmentEstimatorConfig c;
  c.width = width;
  c.height = height;
  c.decimation = decimation;
  return c;
}

}  // namespace rgbt::calibration
