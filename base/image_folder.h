// The one listing of an image folder's frames, shared by the benchmark's sequences and the
// file-backed cameras, and the one naming of them.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace rgbt::base {

// The image files of `folder` (PNG, JPEG, TIFF, BMP, PGM, PPM), sorted by name, hidden ones
// left out. Throws InputError when the folder does not exist; an empty list is the caller's to
// judge.
std::vector<std::filesystem::path> image_files_in(const std::filesystem::path& folder);

// A frame's image name in the RGBT234 layout: 00001v.png for frame 1 with suffix "v".
std::string rgbt234_image_name(std::uint64_t number, std::string_view suffix);

}  // namespace rgbt::base
