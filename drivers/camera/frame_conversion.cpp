// Pixel-format conversion by hand-written loops (no hidden allocations), and thermal gain.
#include "drivers/camera/frame_conversion.h"

#include <algorithm>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>

namespace rgbt::drivers {
namespace {

std::uint8_t clamp_byte(int value) { return static_cast<std::uint8_t>(std::clamp(value, 0, 255)); }

// BT.601 studio range, in 8.8 fixed point.
void yuv_to_bgr(int y, int u, int v, std::uint8_t* out) {
  const int c = 298 * (y - 16);
  const int d = u - 128;
  const int e = v - 128;
  out[0] = clamp_byte((c + 516 * d + 128) >> 8);
  out[1] = clamp_byte((c - 100 * d - 208 * e + 128) >> 8);
  out[2] = clamp_byte((c + 409 * e + 128) >> 8);
}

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

void packed_yuv(const CameraFrame& frame, cv::Mat& bgr, int y0, int u, int y1, int v) {
  for (int row = 0; row < frame.height; ++row) {
    const std::uint8_t* in = frame.data + static_cast<std::size_t>(row) * frame.stride;
    std::uint8_t* out = bgr.ptr<std::uint8_t>(row);
    for (int x = 0; x + 1 < frame.width; x += 2, in += 4, out += 6) {
      yuv_to_bgr(in[y0], in[u], in[v], out);
      yuv_to_bgr(in[y1], in[u], in[v], out + 3);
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
  histogram_.fill(0);
  for (int row = 0; row < frame.height; ++row) {
    const auto* in = reinterpret_cast<const std::uint16_t*>(
        frame.data + static_cast<std::size_t>(row) * frame.stride);
    for (int x = 0; x < frame.width; ++x) ++histogram_[in[x] >> 4];
  }
  const double total = static_cast<double>(frame.width) * frame.height;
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
  const double span = std::max(1.0, high_ - low_);
  const double scale = 255.0 / span;
  for (int row = 0; row < frame.height; ++row) {
    const auto* in = reinterpret_cast<const std::uint16_t*>(
        frame.data + static_cast<std::size_t>(row) * frame.stride);
    std::uint8_t* out = grey.ptr<std::uint8_t>(row);
    for (int x = 0; x < frame.width; ++x) {
      out[x] = clamp_byte(static_cast<int>((in[x] - low_) * scale + 0.5));
    }
  }
}

}  // namespace rgbt::drivers
