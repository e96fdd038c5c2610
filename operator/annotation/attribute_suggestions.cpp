// Measures FM, SV, LR, CM and LI on a sequence's boxes, turntable record and pictures.
#include "operator/annotation/attribute_suggestions.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>

namespace rgbt::op {

namespace {

double linear_size(const Box& b) { return std::sqrt(b.w * b.h); }

// The first frame (0-based) whose box and the previous valid one satisfy `shows`, if any.
std::optional<std::size_t> first_showing(const std::vector<Box>& boxes,
                                         const std::function<bool(const Box&, const Box&)>& shows) {
  const Box* previous = nullptr;
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    if (!is_valid(boxes[k])) continue;
    if (previous != nullptr && shows(*previous, boxes[k])) return k;
    previous = &boxes[k];
  }
  return std::nullopt;
}

}  // namespace

double box_luma(const cv::Mat& visible, const Box& box) {
  if (!is_valid(box)) return std::numeric_limits<double>::quiet_NaN();
  const cv::Rect inside =
      cv::Rect(static_cast<int>(std::floor(box.x - 1)), static_cast<int>(std::floor(box.y - 1)),
               static_cast<int>(std::ceil(box.w)), static_cast<int>(std::ceil(box.h))) &
      cv::Rect(0, 0, visible.cols, visible.rows);
  if (inside.empty()) return std::numeric_limits<double>::quiet_NaN();
  cv::Mat grey;
  cv::cvtColor(visible(inside), grey, cv::COLOR_BGR2GRAY);
  return cv::mean(grey)[0];
}

double picture_box_luma(const std::filesystem::path& file, const Box& box) {
  if (!is_valid(box)) return std::numeric_limits<double>::quiet_NaN();
  return box_luma(cv::imread(file.string(), cv::IMREAD_COLOR), box);
}

std::map<std::string, std::size_t> suggest_attributes(const std::vector<Box>& boxes,
                                                      const std::vector<double>& table_deg,
                                                      const std::vector<double>& luma) {
  std::map<std::string, std::size_t> found;
  const auto note = [&found](const char* attribute, std::optional<std::size_t> frame) {
    if (frame) found[attribute] = *frame + 1;
  };
  note("FM", first_showing(boxes, [](const Box& a, const Box& b) {
         return std::hypot(centre_x(b) - centre_x(a), centre_y(b) - centre_y(a)) > fast_motion_px;
       }));
  const auto first = std::find_if(boxes.begin(), boxes.end(), is_valid);
  if (first != boxes.end()) {
    const double size = linear_size(*first);
    note("SV", first_showing(boxes, [size](const Box&, const Box& b) {
           const double ratio = size / linear_size(b);
           return ratio < scale_ratio_low || ratio > scale_ratio_high;
         }));
  }
  const auto small = std::find_if(boxes.begin(), boxes.end(), [](const Box& b) {
    return is_valid(b) && b.w * b.h < low_resolution_px;
  });
  if (small != boxes.end()) note("LR", static_cast<std::size_t>(small - boxes.begin()));
  // The record holds the angle to 1e-4 degrees: any change written there is the table moving.
  const auto moved = std::find_if(table_deg.begin(), table_deg.end(),
                                  [&table_deg](double deg) { return deg != table_deg.front(); });
  if (moved != table_deg.end()) note("CM", static_cast<std::size_t>(moved - table_deg.begin()));
  // NaN (no box) compares false: a frame without a box is never dark.
  const auto dark =
      std::find_if(luma.begin(), luma.end(), [](double l) { return l < low_illumination_luma; });
  if (dark != luma.end()) note("LI", static_cast<std::size_t>(dark - luma.begin()));
  return found;
}

}  // namespace rgbt::op
