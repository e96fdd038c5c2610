// The size an image file's header claims, read without decoding, so a reader can refuse an
// absurd one before a decoder allocates for it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>

namespace rgbt::base {

struct ImageSize {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
};

// The width and height a PNG's IHDR or a JPEG's frame header gives; nothing for another format
// or a header too damaged to say (the decoder then judges the file).
std::optional<ImageSize> image_header_size(const std::filesystem::path& file);

// The largest image side the rig takes from a file or a driver, so a damaged header or a
// misbehaving driver cannot ask for gigabytes.
inline constexpr std::uint32_t max_image_side = 16384;

// Throws base::InputError naming the file when its header claims a side over max_image_side:
// called before every decode, since OpenCV would allocate up to 2^30 pixels for what a header
// claims.
void refuse_oversized_image(const std::filesystem::path& file);

}  // namespace rgbt::base
