// Lists an image folder's frames by extension, in name order.
#include "base/image_folder.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdio>
#include <string>

#include "base/input_error.h"

namespace rgbt::base {
namespace fs = std::filesystem;
namespace {

bool is_image(const fs::path& file) {
  static constexpr std::array<std::string_view, 8> extensions = {".jpg", ".jpeg", ".png", ".bmp",
                                                                 ".tif", ".tiff", ".pgm", ".ppm"};
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return std::find(extensions.begin(), extensions.end(), extension) != extensions.end();
}

}  // namespace

std::vector<fs::path> image_files_in(const fs::path& folder) {
  if (!fs::is_directory(folder)) throw InputError(folder, 0, "image folder not found");
  std::vector<fs::path> images;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
    // Hidden names are a writer's temporary files (an interrupted capture), never frames.
    if (entry.is_regular_file() && is_image(entry.path()) &&
        entry.path().filename().string()[0] != '.')
      images.push_back(entry.path());
  }
  std::sort(images.begin(), images.end());
  return images;
}

std::string rgbt234_image_name(std::uint64_t number, std::string_view suffix) {
  char digits[24];
  std::snprintf(digits, sizeof digits, "%05llu", static_cast<unsigned long long>(number));
  return std::string(digits) + std::string(suffix) + ".png";
}

}  // namespace rgbt::base
