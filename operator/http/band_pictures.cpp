// The heat blend of the two bands, in OpenCV's inferno colour map.
#include "operator/http/band_pictures.h"

#include <opencv2/imgproc.hpp>

namespace rgbt::op {

cv::Mat heat_blend(const cv::Mat& visible, const cv::Mat& grey) {
  cv::Mat heat;
  cv::applyColorMap(grey, heat, cv::COLORMAP_INFERNO);
  cv::Mat blend;
  cv::addWeighted(visible, 0.5, heat, 0.5, 0.0, blend);
  return blend;
}

}  // namespace rgbt::op
