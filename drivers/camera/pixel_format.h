// The pixel formats the rig's cameras deliver, with their V4L2 codes and sizes.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace rgbt::drivers {

enum class PixelFormat { yuyv, uyvy, mjpeg, grey, y16, rgb24, bgr24 };

std::uint32_t fourcc_of(PixelFormat format);
std::optional<PixelFormat> pixel_format_of(std::uint32_t fourcc);
// The V4L2 code as text: "YUYV", "MJPG", "Y16 ", …
std::string to_string(PixelFormat format);
// Parses a code as a user types it ("Y16" or "Y16 "); throws std::invalid_argument naming the
// formats there are.
PixelFormat pixel_format_named(const std::string& name);
// Bytes per pixel of the uncompressed formats; MJPEG has none and gives 0.
std::uint32_t bytes_per_pixel(PixelFormat format);

}  // namespace rgbt::drivers
