// The pan's column map and the frame moved through it, in fixed point.
#include "calibration/turn_compensation.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace rgbt::calibration {
namespace {

constexpr int one = 256;  // the weights' fixed point, as the registration's
// Within half a weight step of the frame's edge is on it: the weights are rounded that fine.
constexpr double edge = 0.5 / one;
constexpr double radians = std::numbers::pi / 180.0;

}  // namespace

double turn_shift_px(double focal_px, double from_deg, double to_deg) {
  return focal_px * std::tan((from_deg - to_deg) * radians);
}

PanCompensation::PanCompensation(int width, double focal_px)
    : width_(width),
      focal_px_(focal_px),
      column_(static_cast<std::size_t>(width)),
      weight_(static_cast<std::size_t>(width)) {
  if (width < 2 || !(focal_px > 0.0))
    throw std::invalid_argument("pan compensation: a frame of 2 columns or more and a lens");
}

void PanCompensation::turn(double from_deg, double to_deg) {
  const double centre = (width_ - 1) / 2.0;  // pixel x's centre lies at x + ½
  const double turned = (to_deg - from_deg) * radians;
  unmoved_ = true;
  for (int x = 0; x < width_; ++x) {
    const double bearing = std::atan((x - centre) / focal_px_) + turned;
    const double seen = centre + focal_px_ * std::tan(bearing);
    const double s = std::clamp(seen, 0.0, width_ - 1.0);
    const auto k = static_cast<std::size_t>(x);
    if (!(std::abs(bearing) < std::numbers::pi / 2.0 && std::abs(seen - s) <= edge)) {
      weight_[k] = -1;
      unmoved_ = false;
      continue;
    }
    // On the last column, the same sample taken from the neighbour before it.
    const int x0 = std::min(static_cast<int>(std::floor(s)), width_ - 2);
    column_[k] = x0;
    weight_[k] = static_cast<std::int32_t>(std::lround((s - x0) * one));
    // Column x sampled whole from column x: the last column's, from the one before, weighs 1.
    unmoved_ = unmoved_ && ((weight_[k] == 0 && x0 == x) || (weight_[k] == one && x0 + 1 == x));
  }
}

void PanCompensation::move(const cv::Mat& src, cv::Mat& dst) const {
  if (src.size() != dst.size() || src.type() != dst.type() || src.cols != width_)
    throw std::invalid_argument("pan compensation: frames of another size or type");
  if (unmoved_) {
    src.copyTo(dst);
  } else if (src.type() == CV_8UC1) {
    move_rows<std::uint8_t>(src, dst);
  } else if (src.type() == CV_16UC1) {
    move_rows<std::uint16_t>(src, dst);
  } else {
    throw std::invalid_argument("pan compensation: frames must be CV_8UC1 or CV_16UC1");
  }
}

template <typename Pixel>
void PanCompensation::move_rows(const cv::Mat& src, cv::Mat& dst) const {
  for (int y = 0; y < src.rows; ++y) {
    const Pixel* in = src.ptr<Pixel>(y);
    Pixel* out = dst.ptr<Pixel>(y);
    for (int x = 0; x < width_; ++x) {
      const std::int32_t a = weight_[static_cast<std::size_t>(x)];
      if (a < 0) {
        out[x] = 0;
        continue;
      }
      const Pixel* p = in + column_[static_cast<std::size_t>(x)];
      out[x] = static_cast<Pixel>((static_cast<std::int64_t>(p[0]) * (one - a) +
                                   static_cast<std::int64_t>(p[1]) * a + one / 2) /
                                  one);
    }
  }
}

}  // namespace rgbt::calibration
