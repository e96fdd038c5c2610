// Converting between image folders and raw containers, written aside and renamed into place.
#include "drivers/camera/recording_conversion.h"

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "base/image_folder.h"
#include "drivers/camera/frame_conversion.h"
#include "drivers/camera/recorded_frames.h"

namespace rgbt::drivers {
namespace fs = std::filesystem;
namespace {

fs::path aside(const fs::path& to) { return fs::path(to.string() + ".partial"); }

// One image decoded at a time, so memory holds a frame whatever the folder's length.
ConversionSummary folder_to_container(const fs::path& from, const fs::path& to, double fps) {
  ImageFolderReader images(from);
  {
    RawContainerWriter writer(aside(to), images.layout(), images.has_timestamps(), fps);
    for (std::size_t k = 0; k < images.frames(); ++k)
      writer.append(images.decode(k).data, images.has_timestamps() ? images.timestamps()[k] : 0);
    writer.finish();
  }
  fs::rename(aside(to), to);
  return {images.frames(), images.layout(), images.has_timestamps(), ""};
}

std::string image_name(const fs::path& folder, std::size_t k) {
  const std::string name = folder.filename().string();
  return base::rgbt234_image_name(k + 1, name == "visible" ? "v" : name == "infrared" ? "i" : "");
}

// The frame as an image PNG can hold: BGR, 8-bit grey or 16-bit grey; `bgr` is the buffer for
// the formats that need converting.
cv::Mat storable(const RecordedFrames& recording, std::size_t k, cv::Mat& bgr) {
  const FrameLayout& layout = recording.layout();
  auto* data = const_cast<std::uint8_t*>(recording.frame(k));
  switch (layout.format) {
    case PixelFormat::grey:
      return cv::Mat(layout.height, layout.width, CV_8UC1, data, layout.stride);
    case PixelFormat::y16:
      return cv::Mat(layout.height, layout.width, CV_16UC1, data, layout.stride);
    case PixelFormat::bgr24:
      return cv::Mat(layout.height, layout.width, CV_8UC3, data, layout.stride);
    default:
      bgr.create(layout.height, layout.width, CV_8UC3);
      to_bgr(recorded_frame(recording, k), bgr);
      return bgr;
  }
}

ConversionSummary container_to_folder(const fs::path& from, const fs::path& to) {
  const RawContainerFrames recording(from);
  const fs::path partial = aside(to);
  fs::remove_all(partial);
  fs::create_directories(partial);
  std::ofstream stamps;
  if (recording.has_timestamps()) stamps.open(partial / timestamps_file_name);
  cv::Mat bgr;
  for (std::size_t k = 0; k < recording.frames(); ++k) {
    const fs::path image = partial / image_name(to, k);
    if (!cv::imwrite(image.string(), storable(recording, k, bgr)))
      throw std::runtime_error(image.string() + ": cannot write frame " + std::to_string(k + 1));
    if (recording.has_timestamps()) stamps << recording.timestamp_ns(k) << "\n";
    recording.forget_through(k);
  }
  if (recording.has_timestamps() && !stamps.flush())
    throw std::runtime_error((partial / timestamps_file_name).string() + ": cannot write");
  fs::rename(partial, to);
  const PixelFormat format = recording.layout().format;
  const bool lossy = format == PixelFormat::yuyv || format == PixelFormat::uyvy;
  return {
      recording.frames(), recording.layout(), recording.has_timestamps(),
      lossy ? to_string(format) + " frames stored as BGR images: chroma is not kept exactly" : ""};
}

}  // namespace

ConversionSummary convert_recording(const fs::path& from, const fs::path& to, double nominal_fps) {
  if (!fs::exists(from)) throw std::runtime_error(from.string() + ": not found");
  if (fs::exists(to)) throw std::runtime_error(to.string() + ": already exists; not overwritten");
  try {
    if (fs::is_directory(from)) return folder_to_container(from, to, nominal_fps);
    return container_to_folder(from, to);
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(aside(to), ignored);  // a failed conversion leaves nothing behind
    throw;
  }
}

}  // namespace rgbt::drivers
