// The pixel formats' codes as text and their sizes.
#include "drivers/camera/pixel_format.h"

#include <array>
#include <stdexcept>

namespace rgbt::drivers {
namespace {

constexpr std::array<PixelFormat, 7> all_formats = {
    PixelFormat::yuyv, PixelFormat::uyvy,  PixelFormat::mjpeg, PixelFormat::grey,
    PixelFormat::y16,  PixelFormat::rgb24, PixelFormat::bgr24};

}  // namespace

std::optional<PixelFormat> pixel_format_of(std::uint32_t fourcc) {
  for (const PixelFormat format : all_formats) {
    if (fourcc_of(format) == fourcc) return format;
  }
  return std::nullopt;
}

// Bit 31 is not a character: it marks the big-endian twin of a format (v4l2_fourcc_be(); vivid
// lists Y16_BE beside Y16). Printed raw it is a stray 0xa0 byte that breaks a UTF-8 listing.
std::string fourcc_text(std::uint32_t fourcc) {
  constexpr std::uint32_t big_endian = 1u << 31;
  std::string text(4, ' ');
  for (std::size_t i = 0; i < 4; ++i)
    text[i] = static_cast<char>(((fourcc & ~big_endian) >> (8 * i)) & 0xff);
  return (fourcc & big_endian) != 0 ? text + "-BE" : text;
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
