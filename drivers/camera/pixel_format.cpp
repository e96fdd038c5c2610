// V4L2 codes and sizes of the pixel formats.
#include "drivers/camera/pixel_format.h"

#include <linux/videodev2.h>

#include <array>
#include <stdexcept>

#include "drivers/camera/v4l2_io.h"

namespace rgbt::drivers {
namespace {

constexpr std::array<PixelFormat, 7> all_formats = {
    PixelFormat::yuyv, PixelFormat::uyvy,  PixelFormat::mjpeg, PixelFormat::grey,
    PixelFormat::y16,  PixelFormat::rgb24, PixelFormat::bgr24};

}  // namespace

std::uint32_t fourcc_of(PixelFormat format) {
  switch (format) {
    case PixelFormat::yuyv:
      return V4L2_PIX_FMT_YUYV;
    case PixelFormat::uyvy:
      return V4L2_PIX_FMT_UYVY;
    case PixelFormat::mjpeg:
      return V4L2_PIX_FMT_MJPEG;
    case PixelFormat::grey:
      return V4L2_PIX_FMT_GREY;
    case PixelFormat::y16:
      return V4L2_PIX_FMT_Y16;
    case PixelFormat::rgb24:
      return V4L2_PIX_FMT_RGB24;
    case PixelFormat::bgr24:
      return V4L2_PIX_FMT_BGR24;
  }
  return 0;
}

std::optional<PixelFormat> pixel_format_of(std::uint32_t fourcc) {
  for (const PixelFormat format : all_formats) {
    if (fourcc_of(format) == fourcc) return format;
  }
  return std::nullopt;
}

std::string to_string(PixelFormat format) { return fourcc_text(fourcc_of(format)); }

PixelFormat pixel_format_named(const std::string& name) {
  for (const PixelFormat format : all_formats) {
    if (to_string(format) == name || to_string(format) == name + " ") return format;
  }
  throw std::invalid_argument("unknown pixel format \"" + name +
                              "\": YUYV, UYVY, MJPG, GREY, Y16, RGB3, BGR3");
}

std::uint32_t bytes_per_pixel(PixelFormat format) {
  switch (format) {
    case PixelFormat::grey:
      return 1;
    case PixelFormat::yuyv:
    case PixelFormat::uyvy:
    case PixelFormat::y16:
      return 2;
    case PixelFormat::rgb24:
    case PixelFormat::bgr24:
      return 3;
    case PixelFormat::mjpeg:
      return 0;
  }
  return 0;
}

}  // namespace rgbt::drivers
