// The one listing of an image folder's frames, shared by the benchmark's sequences and the
// file-backed cameras.
#pragma once

#include <filesystem>
#include <vector>

namespace rgbt::base {

// The image files of `folder` (PNG, JPEG, TIFF, BMP, PGM, PPM), sorted by name, hidden ones
// left out. Throws InputError when the folder does not exist; an empty list is the caller's to
// judge.
std::vector<std::filesystem::path> image_files_in(const std::filesystem::path& folder);

}  // namespace rgbt::base
