// Decodes an image folder into one buffer, then paces it out like a camera.
#include "drivers/camera/image_folder_camera.h"

#include <algorithm>
#include <cstring>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>

#include "rt/monotonic_clock.h"

namespace rgbt::drivers {
namespace fs = std::filesystem;
namespace {

std::vector<fs::path> images_in(const fs::path& folder) {
  if (!fs::is_directory(folder))
    throw std::runtime_error(folder.string() + ": image folder not found");
  std::vector<fs::path> images;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
    std::string extension = entry.path().extension().string();
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (extension == ".png" || extension == ".jpg" || extension == ".jpeg" || extension == ".tif" ||
        extension == ".tiff" || extension == ".bmp") {
      images.push_back(entry.path());
    }
  }
  std::sort(images.begin(), images.end());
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

}  // namespace

ImageFolderCamera::ImageFolderCamera(ImageFolderOptions options) : options_(options) {}

void ImageFolderCamera::configure(const CameraConfig& config) {
  const std::vector<fs::path> files = images_in(config.device);
  granted_ = config;
  pixels_.clear();
  for (std::size_t k = 0; k < files.size(); ++k) {
    const cv::Mat image = cv::imread(files[k].string(), cv::IMREAD_UNCHANGED);
    if (image.empty())
      throw std::runtime_error(files[k].string() + ": frame " + std::to_string(k + 1) +
                               ": cannot decode");
    const PixelFormat format = format_of(image, files[k]);
    if (k == 0) {
      granted_.width = image.cols;
      granted_.height = image.rows;
      granted_.format = format;
      stride_ = static_cast<std::uint32_t>(image.cols * image.elemSize());
      frame_bytes_ = static_cast<std::size_t>(stride_) * image.rows;
      pixels_.reserve(frame_bytes_ * files.size());
    } else if (image.cols != granted_.width || image.rows != granted_.height ||
               format != granted_.format) {
      throw std::runtime_error(files[k].string() + ": frame " + std::to_string(k + 1) + " is " +
                               std::to_string(image.cols) + "x" + std::to_string(image.rows) + " " +
                               to_string(format) + ", the sequence started " +
                               std::to_string(granted_.width) + "x" +
                               std::to_string(granted_.height) + " " + to_string(granted_.format));
    }
    for (int row = 0; row < image.rows; ++row) {
      const std::uint8_t* line = image.ptr<std::uint8_t>(row);
      pixels_.insert(pixels_.end(), line, line + stride_);
    }
  }
  frame_count_ = files.size();
  granted_.fps = static_cast<int>(std::lround(options_.fps));
  granted_.buffers = 1;
}

void ImageFolderCamera::start() {
  streaming_ = true;
  position_ = 0;
  start_ns_ = rt::monotonic_ns();
}

NextStatus ImageFolderCamera::next(std::int64_t deadline_ns, CameraFrame& frame) {
  while (true) {
    if (!streaming_ || (!options_.loop && position_ >= frame_count_)) return NextStatus::lost;
    const std::uint64_t number = position_;
    const std::int64_t due = options_.fps > 0
                                 ? start_ns_ + static_cast<std::int64_t>(
                                                   static_cast<double>(number) * 1e9 / options_.fps)
                                 : rt::monotonic_ns();
    if (due > deadline_ns) {
      rt::sleep_until_ns(deadline_ns);
      ++counters_.timed_out;
      return NextStatus::timeout;
    }
    rt::sleep_until_ns(due);
    ++position_;
    if (options_.drop_every > 0 &&
        (number + 1) % static_cast<std::uint64_t>(options_.drop_every) == 0) {
      ++counters_.dropped;
      continue;
    }
    const std::size_t index = number % frame_count_;
    frame.data = pixels_.data() + index * frame_bytes_;
    frame.bytes = static_cast<std::uint32_t>(frame_bytes_);
    frame.width = granted_.width;
    frame.height = granted_.height;
    frame.stride = stride_;
    frame.format = granted_.format;
    frame.timestamp_ns = due;
    frame.sequence = number;
    frame.slot = static_cast<int>(index);
    ++counters_.delivered;
    return NextStatus::frame;
  }
}

}  // namespace rgbt::drivers
