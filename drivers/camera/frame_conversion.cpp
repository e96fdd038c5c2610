// Pixel-format conversion by hand-written loops (no hidden allocations), and thermal gain.
#include "drivers/camera/frame_conversion.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>

namespace rgbt::drivers {
namespace {

std::uint8_t clamp_byte(int value) { return static_cast<std::uint8_t>(std::clamp(value, 0, 255)); }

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

// BT.601 studio range in 8.8 fixed point, in plain integer arithmetic the compiler vectorises.
// (cv::cvtColor is faster still, but its parallel loop allocates on every call.)
void packed_yuv(const CameraFrame& frame, cv::Mat& bgr, int y0, int u, int y1, int v) {
  const int pairs = frame.width / 2;
  for (int row = 0; row < frame.height; ++row) {
    const std::uint8_t* in = frame.data + static_cast<std::size_t>(row) * frame.stride;
    std::uint8_t* out = bgr.ptr<std::uint8_t>(row);
    for (int p = 0; p < pairs; ++p) {
      const std::uint8_t* q = in + 4 * p;
      const int d = q[u] - 128;
      const int e = q[v] - 128;
      const int blue = 516 * d + 128;
      const int green = -100 * d - 208 * e + 128;
      const int red = 409 * e + 128;
      const int first = 298 * (q[y0] - 16);
      const int second = 298 * (q[y1] - 16);
      std::uint8_t* o = out + 6 * p;
      o[0] = static_cast<std::uint8_t>(std::min(255, std::max(0, (first + blue) >> 8)));
      o[1] = static_cast<std::uint8_t>(std::min(255, std::max(0, (first + green) >> 8)));
      o[2] = static_cast<std::uint8_t>(std::min(255, std::max(0, (first + red) >> 8)));
      o[3] = static_cast<std::uint8_t>(std::min(255, std::max(0, (second + blue) >> 8)));
      o[4] = static_cast<std::uint8_t>(std::min(255, std::max(0, (second + green) >> 8)));
      o[5] = static_cast<std::uint8_t>(std::min(255, std::max(0, (second + red) >> 8)));
    }
  }
}

}  // namespace

void to_bgr(const CameraFrame& frame, cv::Mat& bgr) {
  check_fits(frame, bgr, CV_8UC3);
  switch (frame.format) {
    case PixelFormat::yuyv:
      return packed_yuv(frame, bgr, 0, 1, 2, 3);
    case PixelFormat::uyvy:
      return packed_yuv(frame, bgr, 1, 0, 3, 2);
    case PixelFormat::bgr24:
    case PixelFormat::rgb24:
      for (int row = 0; row < frame.height; ++row) {
        const std::uint8_t* in = frame.data + static_cast<std::size_t>(row) * frame.stride;
        std::uint8_t* out = bgr.ptr<std::uint8_t>(row);
        if (frame.format == PixelFormat::bgr24) {
          std::memcpy(out, in, static_cast<std::size_t>(frame.width) * 3);
          continue;
        }
        for (int x = 0; x < frame.width; ++x) {
          out[3 * x] = in[3 * x + 2];
          out[3 * x + 1] = in[3 * x + 1];
          out[3 * x + 2] = in[3 * x];
        }
      }
      return;
    case PixelFormat::grey:
      for (int row = 0; row < frame.height; ++row) {
        const std::uint8_t* in = frame.data + static_cast<std::size_t>(row) * frame.stride;
        std::uint8_t* out = bgr.ptr<std::uint8_t>(row);
        for (int x = 0; x < frame.width; ++x) out[3 * x] = out[3 * x + 1] = out[3 * x + 2] = in[x];
      }
      return;
    case PixelFormat::mjpeg: {
      // OpenCV's JPEG decoder allocates its output: the one conversion that does.
      const cv::Mat encoded(1, static_cast<int>(frame.bytes), CV_8UC1,
                            const_cast<std::uint8_t*>(frame.data));
      const cv::Mat decoded = cv::imdecode(encoded, cv::IMREAD_COLOR);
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
  // Every other pixel of every other row: the percentiles of a quarter sample are as good.
  histogram_.fill(0);
  double total = 0.0;
  for (int row = 0; row < frame.height; row += 2) {
    const auto* in = reinterpret_cast<const std::uint16_t*>(
        frame.data + static_cast<std::size_t>(row) * frame.stride);
    for (int x = 0; x < frame.width; x += 2) ++histogram_[in[x] >> 4];
    total += (frame.width + 1) / 2;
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
  if (frame.format == PixelFormat::grey) {
    for (int row = 0; row < frame.height; ++row) {
      std::memcpy(grey.ptr<std::uint8_t>(row),
                  frame.data + static_cast<std::size_t>(row) * frame.stride,
                  static_cast<std::size_t>(frame.width));
    }
    return;
  }
  if (frame.format != PixelFormat::y16) {
    throw std::runtime_error("thermal frames must be Y16 or GREY, got " + to_string(frame.format));
  }
  if (mapping_.mode == ThermalMapping::Mode::automatic) follow_range(frame);
  // One table entry per count, rebuilt each frame over the mapped range, then a lookup a pixel.
  const double scale = 255.0 / std::max(1.0, high_ - low_);
  const auto first = static_cast<std::ptrdiff_t>(std::clamp(std::ceil(low_), 0.0, 65535.0));
  const auto last = static_cast<std::ptrdiff_t>(std::clamp(std::floor(high_), 0.0, 65535.0));
  std::fill(lookup_.begin(), lookup_.begin() + first, std::uint8_t{0});
  std::fill(lookup_.begin() + last, lookup_.end(), std::uint8_t{255});
  for (std::ptrdiff_t count = first; count < last; ++count) {
    lookup_[static_cast<std::size_t>(count)] =
        clamp_byte(static_cast<int>((static_cast<double>(count) - low_) * scale + 0.5));
  }
  for (int row = 0; row < frame.height; ++row) {
    const auto* in = reinterpret_cast<const std::uint16_t*>(
        frame.data + static_cast<std::size_t>(row) * frame.stride);
    std::uint8_t* out = grey.ptr<std::uint8_t>(row);
    for (int x = 0; x < frame.width; ++x) out[x] = lookup_[in[x]];
  }
}

}  // namespace rgbt::drivers
