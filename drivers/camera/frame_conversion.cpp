// Pixel-format conversion into preallocated images (OpenCV's SIMD kernels), and thermal gain.
#include "drivers/camera/frame_conversion.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

namespace rgbt::drivers {
namespace {

void check_fits(const CameraFrame& frame, const cv::Mat& out, int type) {
  if (out.rows != frame.height || out.cols != frame.width || out.type() != type) {
    throw std::runtime_error("frame " + std::to_string(frame.sequence) +
                             ": the output buffer is not " + std::to_string(frame.width) + "×" +
                             std::to_string(frame.height));
  }
  if (frame.format != PixelFormat::mjpeg &&
      frame.bytes <
          static_cast<std::uint64_t>(frame.stride) * static_cast<std::uint64_t>(frame.height)) {
    throw std::runtime_error("frame " + std::to_string(frame.sequence) + ": " +
                             std::to_string(frame.bytes) + " bytes, too few for its size");
  }
}

// A header over the driver's buffer, no copy. cv::cvtColor into an image of the right size and
// type writes in place and allocates nothing (the allocation test counts it).
cv::Mat packed_view(const CameraFrame& frame, int type) {
  return cv::Mat(frame.height, frame.width, type, const_cast<std::uint8_t*>(frame.data),
                 frame.stride);
}

}  // namespace

void convert_on_calling_thread() { cv::setNumThreads(0); }

void to_bgr(const CameraFrame& frame, cv::Mat& bgr) {
  check_fits(frame, bgr, CV_8UC3);
  switch (frame.format) {
    case PixelFormat::yuyv:
      return cv::cvtColor(packed_view(frame, CV_8UC2), bgr, cv::COLOR_YUV2BGR_YUYV);
    case PixelFormat::uyvy:
      return cv::cvtColor(packed_view(frame, CV_8UC2), bgr, cv::COLOR_YUV2BGR_UYVY);
    case PixelFormat::bgr24:
      return packed_view(frame, CV_8UC3).copyTo(bgr);
    case PixelFormat::rgb24:
      return cv::cvtColor(packed_view(frame, CV_8UC3), bgr, cv::COLOR_RGB2BGR);
    case PixelFormat::grey:
      return cv::cvtColor(packed_view(frame, CV_8UC1), bgr, cv::COLOR_GRAY2BGR);
    case PixelFormat::mjpeg: {
      // OpenCV's JPEG decoder allocates its output: the one conversion that does.
      // OpenCV asserts on an empty buffer: a driver's empty frame is corrupt data like any other.
      const cv::Mat decoded = frame.bytes == 0
                                  ? cv::Mat()
                                  : cv::imdecode(cv::Mat(1, static_cast<int>(frame.bytes), CV_8UC1,
                                                         const_cast<std::uint8_t*>(frame.data)),
                                                 cv::IMREAD_COLOR);
      if (decoded.size() != bgr.size()) {
        throw std::runtime_error("frame " + std::to_string(frame.sequence) +
                                 ": corrupt MJPEG data");
      }
      decoded.copyTo(bgr);
      return;
    }
    case PixelFormat::y16:
      throw std::runtime_error("Y16 is thermal: convert it with ThermalConverter");
  }
}

ThermalConverter::ThermalConverter(ThermalMapping mapping) : mapping_(mapping) {
  if (mapping_.mode == ThermalMapping::Mode::fixed) {
    low_ = mapping_.low;
    high_ = mapping_.high;
  }
}

// The percentiles of this frame's counts, blended into the running range.
void ThermalConverter::follow_range(const CameraFrame& frame) {
  // Every 4th pixel of every 4th row: 19,200 samples at 640×480 put the 1% and 99% points
  // within 0.1% of rank, and cost a sixteenth of a full pass.
  histogram_.fill(0);
  double total = 0.0;
  for (int row = 0; row < frame.height; row += sample_step) {
    const auto* in = reinterpret_cast<const std::uint16_t*>(
        frame.data + static_cast<std::size_t>(row) * frame.stride);
    for (int x = 0; x < frame.width; x += sample_step) ++histogram_[in[x] >> 4];
    total += (frame.width + sample_step - 1) / sample_step;
  }
  double seen = 0.0;
  double low = 0.0;
  double high = 65535.0;
  bool low_found = false;
  for (int bin = 0; bin < histogram_bins; ++bin) {
    seen += histogram_[static_cast<std::size_t>(bin)];
    if (!low_found && seen >= mapping_.low_percentile * total) {
      low = bin * 16.0;
      low_found = true;
    }
    if (seen >= mapping_.high_percentile * total) {
      high = bin * 16.0 + 15.0;
      break;
    }
  }
  const double a = started_ ? mapping_.smoothing : 1.0;
  low_ += a * (low - low_);
  high_ += a * (high - high_);
  started_ = true;
}

void ThermalConverter::convert(const CameraFrame& frame, cv::Mat& grey) {
  check_fits(frame, grey, CV_8UC1);
  if (frame.format == PixelFormat::grey) return packed_view(frame, CV_8UC1).copyTo(grey);
  if (frame.format != PixelFormat::y16) {
    throw std::runtime_error("thermal frames must be Y16 or GREY, got " + to_string(frame.format));
  }
  if (mapping_.mode == ThermalMapping::Mode::automatic) follow_range(frame);
  // counts → (counts − low) · 255 / (high − low), rounded and saturated, in OpenCV's SIMD kernel.
  const double scale = 255.0 / std::max(1.0, high_ - low_);
  packed_view(frame, CV_16UC1).convertTo(grey, CV_8U, scale, -low_ * scale);
}

}  // namespace rgbt::drivers
