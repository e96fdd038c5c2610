// Patch-weight heat maps over the tracked box, for `rgbt-rig track --weights DIR`.
#include "app/weight_maps.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace rgbt::app {
namespace {

constexpr int long_side = 128;
constexpr int bar_height = 10;

// The box's pixels (1-based box), clipped to the frame, as 8-bit BGR.
cv::Mat box_pixels(const FrameSet& frames, const Box& box) {
  const cv::Mat& source = frames.visible.empty() ? frames.infrared : frames.visible;
  const cv::Rect inside =
      cv::Rect(static_cast<int>(std::floor(box.x - 1.0)), static_cast<int>(std::floor(box.y - 1.0)),
               std::max(1, static_cast<int>(std::lround(box.w))),
               std::max(1, static_cast<int>(std::lround(box.h)))) &
      cv::Rect(0, 0, source.cols, source.rows);
  cv::Mat bgr;
  if (inside.area() == 0) return cv::Mat(1, 1, CV_8UC3, cv::Scalar::all(0));
  if (source.channels() == 1) {
    cv::cvtColor(source(inside), bgr, cv::COLOR_GRAY2BGR);
  } else {
    bgr = source(inside).clone();
  }
  return bgr;
}

}  // namespace

void write_weight_map(const std::filesystem::path& path, const FrameSet& frames, const Box& box,
                      const PatchWeights& weights) {
  const cv::Mat pixels = box_pixels(frames, box);
  const double k = static_cast<double>(long_side) / std::max(pixels.cols, pixels.rows);
  const cv::Size size(std::max(weight_grid_side, static_cast<int>(std::lround(pixels.cols * k))),
                      std::max(weight_grid_side, static_cast<int>(std::lround(pixels.rows * k))));
  cv::Mat scaled;
  cv::resize(pixels, scaled, size, 0, 0, cv::INTER_AREA);
  cv::Mat grid(weight_grid_side, weight_grid_side, CV_8UC1);
  for (int i = 0; i < weight_grid_side * weight_grid_side; ++i)
    grid.at<uchar>(i / weight_grid_side, i % weight_grid_side) = cv::saturate_cast<uchar>(
        255.0 * std::clamp(static_cast<double>(weights[static_cast<std::size_t>(i)]), 0.0, 1.0));
  cv::Mat heat;
  cv::resize(grid, heat, size, 0, 0, cv::INTER_NEAREST);
  cv::applyColorMap(heat, heat, cv::COLORMAP_JET);
  cv::Mat picture(size.height + bar_height, size.width, CV_8UC3, cv::Scalar::all(0));
  cv::addWeighted(scaled, 0.45, heat, 0.55, 0.0, picture(cv::Rect(0, 0, size.width, size.height)));
  cv::Mat bar(1, size.width, CV_8UC1);
  for (int x = 0; x < size.width; ++x)
    bar.at<uchar>(0, x) = cv::saturate_cast<uchar>(255.0 * x / std::max(1, size.width - 1));
  cv::resize(bar, bar, cv::Size(size.width, bar_height), 0, 0, cv::INTER_NEAREST);
  cv::applyColorMap(bar, picture(cv::Rect(0, size.height, size.width, bar_height)),
                    cv::COLORMAP_JET);
  if (!cv::imwrite(path.string(), picture))
    throw std::runtime_error("cannot write the patch-weight map " + path.string());
}

}  // namespace rgbt::app
