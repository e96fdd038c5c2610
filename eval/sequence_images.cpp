// Lists and decodes a sequence's visible and infrared image files.
#include "eval/sequence_images.h"

#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

#include "base/image_folder.h"
#include "base/image_header.h"
#include "base/input_error.h"

namespace rgbt::eval {
namespace fs = std::filesystem;
namespace {

std::vector<fs::path> images_in(const fs::path& directory,
                                std::initializer_list<const char*> names) {
  for (const char* name : names) {
    const fs::path folder = directory / name;
    if (fs::is_directory(folder)) return base::image_files_in(folder);
  }
  return {};
}

cv::Mat decode(const fs::path& file, int flags) {
  base::refuse_oversized_image(file);
  cv::Mat image = cv::imread(file.string(), flags);
  if (image.empty()) throw base::InputError(file, 0, "cannot decode image");
  return image;
}

// Benchmarks store thermal as 8-bit; a raw 16-bit frame is stretched over its own range.
cv::Mat infrared_8bit(const fs::path& file) {
  cv::Mat raw = decode(file, cv::IMREAD_ANYDEPTH | cv::IMREAD_GRAYSCALE);
  if (raw.depth() == CV_8U) return raw;
  cv::Mat grey;
  cv::normalize(raw, grey, 0, 255, cv::NORM_MINMAX, CV_8U);
  return grey;
}

}  // namespace

std::size_t SequenceFiles::frames() const {
  if (visible.empty()) return infrared.size();
  if (infrared.empty()) return visible.size();
  return std::min(visible.size(), infrared.size());
}

SequenceFiles find_sequence_files(const fs::path& directory) {
  if (!fs::is_directory(directory))
    throw base::InputError(directory, 0, "sequence folder not found");
  SequenceFiles files{directory, images_in(directory, {"visible", "v"}),
                      images_in(directory, {"infrared", "i"})};
  if (files.visible.empty() && files.infrared.empty()) {
    throw base::InputError(directory, 0,
                           "no images: expected visible/ or infrared/ (GTOT: v/, i/)");
  }
  return files;
}

FrameSet decode_frame(const SequenceFiles& files, std::size_t index) {
  FrameSet frames;
  if (!files.visible.empty()) frames.visible = decode(files.visible[index], cv::IMREAD_COLOR);
  if (!files.infrared.empty()) frames.infrared = infrared_8bit(files.infrared[index]);
  if (!frames.visible.empty() && !frames.infrared.empty() &&
      frames.visible.size() != frames.infrared.size()) {
    throw base::InputError(
        files.infrared[index], 0,
        "infrared frame size differs from the visible frame " + files.visible[index].string());
  }
  return frames;
}

void write_png(const fs::path& file, const cv::Mat& image) {
  if (!cv::imwrite(file.string(), image))
    throw std::runtime_error("cannot write image " + file.string());
}

}  // namespace rgbt::eval
