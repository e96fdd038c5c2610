// Reads the pixel size from a PNG's or a JPEG's header.
#include "base/image_header.h"

#include <algorithm>
#include <array>
#include <fstream>
#include <string>

#include "base/input_error.h"

namespace rgbt::base {
namespace {

std::uint32_t big_endian(const std::uint8_t* bytes, int count) {
  std::uint32_t value = 0;
  for (int i = 0; i < count; ++i) value = value << 8 | bytes[i];
  return value;
}

// The PNG signature, then the IHDR chunk's length and type, then its width and height.
std::optional<ImageSize> png_size(std::ifstream& in) {
  constexpr std::array<std::uint8_t, 16> start = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n',
                                                  0,    0,   0,   13,  'I',  'H',  'D',  'R'};
  std::array<std::uint8_t, 24> head{};
  in.seekg(0);
  if (!in.read(reinterpret_cast<char*>(head.data()), head.size()) ||
      !std::equal(start.begin(), start.end(), head.begin()))
    return std::nullopt;
  return ImageSize{big_endian(&head[16], 4), big_endian(&head[20], 4)};
}

// JPEG segments up to the first start-of-frame marker (SOF0–SOF15 less DHT, JPG and DAC),
// whose body holds the precision, then height and width.
std::optional<ImageSize> jpeg_size(std::ifstream& in) {
  std::array<std::uint8_t, 2> soi{};
  in.seekg(0);
  if (!in.read(reinterpret_cast<char*>(soi.data()), 2) || soi[0] != 0xff || soi[1] != 0xd8)
    return std::nullopt;
  std::array<std::uint8_t, 9> segment{};  // marker, length, then a frame header's first 5 bytes
  while (in.read(reinterpret_cast<char*>(segment.data()), 4)) {
    if (segment[0] != 0xff) return std::nullopt;
    const std::uint8_t marker = segment[1];
    const std::uint32_t length = big_endian(&segment[2], 2);
    if (length < 2) return std::nullopt;
    const bool frame =
        marker >= 0xc0 && marker <= 0xcf && marker != 0xc4 && marker != 0xc8 && marker != 0xcc;
    if (frame) {
      if (!in.read(reinterpret_cast<char*>(&segment[4]), 5)) return std::nullopt;
      return ImageSize{big_endian(&segment[7], 2), big_endian(&segment[5], 2)};
    }
    in.seekg(length - 2, std::ios::cur);
  }
  return std::nullopt;
}

}  // namespace

std::optional<ImageSize> image_header_size(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  if (const std::optional<ImageSize> png = png_size(in)) return png;
  in.clear();
  return jpeg_size(in);
}

void refuse_oversized_image(const std::filesystem::path& file) {
  const std::optional<ImageSize> claimed = image_header_size(file);
  if (claimed && (claimed->width > max_image_side || claimed->height > max_image_side))
    throw InputError(file, 0,
                     "claims " + std::to_string(claimed->width) + "x" +
                         std::to_string(claimed->height) + " pixels, each side at most " +
                         std::to_string(max_image_side));
}

}  // namespace rgbt::base
