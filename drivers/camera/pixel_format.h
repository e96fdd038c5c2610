// The pixel formats the rig's cameras deliver, with their four-character codes and sizes. The
// codes are the ones V4L2 and the raw container use; only the V4L2 backend checks them against
// the kernel's header (v4l2_camera.cpp), so nothing else includes it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace rgbt::drivers {

enum class PixelFormat { yuyv, uyvy, mjpeg, grey, y16, rgb24, bgr24 };

// A code from its four characters, first in the low byte, as V4L2's v4l2_fourcc() builds it.
constexpr std::uint32_t fourcc(char a, char b, char c, char d) {
  return static_cast<std::uint32_t>(static_cast<unsigned char>(a)) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b)) << 8 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(c)) << 16 |
         static_cast<std::uint32_t>(static_cast<unsigned char>(d)) << 24;
}

constexpr std::uint32_t fourcc_of(PixelFormat format) {
  switch (format) {
    case PixelFormat::yuyv:
      return fourcc('Y', 'U', 'Y', 'V');
    case PixelFormat::uyvy:
      return fourcc('U', 'Y', 'V', 'Y');
    case PixelFormat::mjpeg:
      return fourcc('M', 'J', 'P', 'G');
    case PixelFormat::grey:
      return fourcc('G', 'R', 'E', 'Y');
    case PixelFormat::y16:
      return fourcc('Y', '1', '6', ' ');
    case PixelFormat::rgb24:
      return fourcc('R', 'G', 'B', '3');
    case PixelFormat::bgr24:
      return fourcc('B', 'G', 'R', '3');
  }
  return 0;
}

std::optional<PixelFormat> pixel_format_of(std::uint32_t fourcc);
// The four characters of a code ("YUYV"), "-BE" added for a big-endian one ("Y16 -BE", as
// v4l2-ctl prints it).
std::string fourcc_text(std::uint32_t fourcc);
// The code as text: "YUYV", "MJPG", "Y16 ", …
std::string to_string(PixelFormat format);
// Parses a code as a user types it ("Y16" or "Y16 "); throws std::invalid_argument naming the
// formats there are.
PixelFormat pixel_format_named(const std::string& name);
// Bytes per pixel of the uncompressed formats; MJPEG has none and gives 0.
std::uint32_t bytes_per_pixel(PixelFormat format);

}  // namespace rgbt::drivers
