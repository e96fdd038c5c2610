// Decoding an image folder (and its timestamps) frame by frame or into memory; choosing folder
// or container.
#include "drivers/camera/recorded_frames.h"

#include <charconv>
#include <cstring>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>

#include "base/image_folder.h"
#include "base/image_header.h"

namespace rgbt::drivers {
namespace fs = std::filesystem;
namespace {

std::vector<fs::path> images_in(const fs::path& folder) {
  std::vector<fs::path> images = base::image_files_in(folder);
  if (images.empty()) throw std::runtime_error(folder.string() + ": no images");
  return images;
}

PixelFormat format_of(const cv::Mat& image, const fs::path& file) {
  if (image.type() == CV_8UC3) return PixelFormat::bgr24;
  if (image.type() == CV_8UC1) return PixelFormat::grey;
  if (image.type() == CV_16UC1) return PixelFormat::y16;
  throw std::runtime_error(file.string() +
                           ": unsupported pixel type (8-bit colour, 8- or 16-bit grey)");
}

std::string frame_text(std::size_t k) { return "frame " + std::to_string(k + 1); }

// With `only_first`, the lines past `frames` are not read.
std::vector<std::int64_t> read_timestamps(const fs::path& file, std::size_t frames,
                                          bool only_first) {
  std::vector<std::int64_t> stamps;
  std::ifstream in(file);
  if (!in) return stamps;
  std::string line;
  for (std::size_t number = 1; !(only_first && stamps.size() == frames) && std::getline(in, line);
       ++number) {
    if (line.empty()) continue;
    std::int64_t value = 0;
    const auto [end, error] = std::from_chars(line.data(), line.data() + line.size(), value);
    if (error != std::errc{} || end != line.data() + line.size())
      throw std::runtime_error(file.string() + ":" + std::to_string(number) + ": \"" + line +
                               "\" is not a timestamp in nanoseconds");
    if (value < 0 || value > max_timestamp_ns)
      throw std::runtime_error(file.string() + ":" + std::to_string(number) + ": timestamp " +
                               line + " ns is outside 0 to 2^60 ns");
    if (!stamps.empty() && value < stamps.back())
      throw std::runtime_error(file.string() + ":" + std::to_string(number) +
                               ": timestamp runs backwards");
    stamps.push_back(value);
  }
  if (stamps.size() != frames)
    throw std::runtime_error(file.string() + ": " + std::to_string(stamps.size()) +
                             " timestamps for " + std::to_string(frames) + " images");
  return stamps;
}

}  // namespace

ImageFolderReader::ImageFolderReader(const fs::path& folder, std::size_t first_frames)
    : images_(images_in(folder)) {
  if (first_frames > 0 && first_frames < images_.size()) images_.resize(first_frames);
  decode(0);
  timestamps_ = read_timestamps(folder / timestamps_file_name, images_.size(), first_frames > 0);
}

const cv::Mat& ImageFolderReader::decode(std::size_t k) {
  if (!image_.empty() && k == decoded_) return image_;
  base::refuse_oversized_image(images_[k]);
  image_ = cv::imread(images_[k].string(), cv::IMREAD_UNCHANGED);
  if (image_.empty())
    throw std::runtime_error(images_[k].string() + ": " + frame_text(k) + ": cannot decode");
  const PixelFormat format = format_of(image_, images_[k]);
  if (k == 0) {
    layout_ = {image_.cols, image_.rows, format,
               static_cast<std::uint32_t>(image_.cols * image_.elemSize())};
  } else if (image_.cols != layout_.width || image_.rows != layout_.height ||
             format != layout_.format) {
    throw std::runtime_error(images_[k].string() + ": " + frame_text(k) + " is " +
                             std::to_string(image_.cols) + "x" + std::to_string(image_.rows) + " " +
                             to_string(format) + ", the sequence started " +
                             std::to_string(layout_.width) + "x" + std::to_string(layout_.height) +
                             " " + to_string(layout_.format));
  }
  if (!image_.isContinuous()) image_ = image_.clone();
  decoded_ = k;
  return image_;
}

ImageFolderFrames::ImageFolderFrames(const fs::path& folder, std::size_t first_frames,
                                     std::size_t max_bytes) {
  ImageFolderReader images(folder, first_frames);
  layout_ = images.layout();
  count_ = images.frames();
  if (count_ > max_bytes / layout_.frame_bytes())
    throw std::runtime_error(folder.string() + ": " + std::to_string(count_) + " frames of " +
                             std::to_string(layout_.width) + "x" + std::to_string(layout_.height) +
                             " are more than the " + std::to_string(max_bytes >> 20) +
                             " MiB a folder is decoded into; `rgbt-rig convert " + folder.string() +
                             " FILE.rgbtraw` makes a raw container, which is read from disk");
  pixels_.resize(layout_.frame_bytes() * count_);
  for (std::size_t k = 0; k < count_; ++k) {
    const cv::Mat& image = images.decode(k);
    std::memcpy(pixels_.data() + k * layout_.frame_bytes(), image.data, layout_.frame_bytes());
  }
  timestamps_ = images.timestamps();
}

CameraFrame recorded_frame(const RecordedFrames& recording, std::size_t k) {
  const FrameLayout& layout = recording.layout();
  CameraFrame frame;
  frame.data = recording.frame(k);
  frame.bytes = static_cast<std::uint32_t>(layout.frame_bytes());
  frame.width = layout.width;
  frame.height = layout.height;
  frame.stride = layout.stride;
  frame.format = layout.format;
  frame.sequence = k;
  frame.slot = static_cast<int>(k);
  return frame;
}

std::unique_ptr<RecordedFrames> open_recording(const fs::path& path, std::size_t first_frames) {
  if (fs::is_directory(path)) return std::make_unique<ImageFolderFrames>(path, first_frames);
  return std::make_unique<RawContainerFrames>(path);
}

}  // namespace rgbt::drivers
