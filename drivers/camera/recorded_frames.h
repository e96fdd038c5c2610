// Recorded frames a file-backed camera serves: an image folder decoded once, or a raw
// container mapped from disk. Either may carry a capture timestamp per frame.
#pragma once

#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "drivers/camera/camera.h"
#include "drivers/camera/raw_container.h"

namespace rgbt::drivers {

class RecordedFrames {
 public:
  virtual ~RecordedFrames() = default;
  virtual const FrameLayout& layout() const = 0;
  virtual std::size_t frames() const = 0;
  virtual const std::uint8_t* frame(std::size_t k) const = 0;
  virtual bool has_timestamps() const = 0;
  virtual std::int64_t timestamp_ns(std::size_t k) const = 0;
  virtual double nominal_fps() const = 0;  // 0 when the recording does not say
};

// The images of a folder sorted by name (base::image_files_in), decoded one at a time: colour
// as BGR24, 8-bit grey as GREY, 16-bit grey as Y16. The optional `timestamps.txt` beside them
// holds one capture time in nanoseconds per line, one line per image.
class ImageFolderReader {
 public:
  // Decodes the first image for the layout and reads the timestamps. Throws std::runtime_error
  // naming the file (and frame or line) for no images, an unreadable first image, and a
  // malformed or mis-counted timestamps file. A nonzero `first_frames` takes only that many
  // images and timestamps: an interrupted session's complete frames, whatever lies past them.
  explicit ImageFolderReader(const std::filesystem::path& folder, std::size_t first_frames = 0);

  const FrameLayout& layout() const { return layout_; }
  std::size_t frames() const { return images_.size(); }
  bool has_timestamps() const { return !timestamps_.empty(); }
  const std::vector<std::int64_t>& timestamps() const { return timestamps_; }
  // Frame k, its lines back to back (layout().stride apart); throws naming the file and frame
  // for an image that cannot be decoded or whose size or type differs from the first.
  const cv::Mat& decode(std::size_t k);

 private:
  std::vector<std::filesystem::path> images_;
  FrameLayout layout_;
  cv::Mat image_;
  std::size_t decoded_ = 0;  // the frame in image_
  std::vector<std::int64_t> timestamps_;
};

// An image folder decoded once into memory, so replay decodes nothing per frame: at most 4 GiB,
// 4,500 frames of 640×480 colour, the longest RGBT234 sequence four times over.
inline constexpr std::size_t max_decoded_folder_bytes = std::size_t{4} << 30;

// An image folder decoded once into memory, so replay decodes nothing per frame.
class ImageFolderFrames final : public RecordedFrames {
 public:
  // A folder whose frames decode to more than `max_bytes` is refused, pointing at a raw container,
  // which is mapped from disk rather than held.
  explicit ImageFolderFrames(const std::filesystem::path& folder, std::size_t first_frames = 0,
                             std::size_t max_bytes = max_decoded_folder_bytes);

  const FrameLayout& layout() const override { return layout_; }
  std::size_t frames() const override { return count_; }
  const std::uint8_t* frame(std::size_t k) const override {
    return pixels_.data() + k * layout_.frame_bytes();
  }
  bool has_timestamps() const override { return !timestamps_.empty(); }
  std::int64_t timestamp_ns(std::size_t k) const override { return timestamps_[k]; }
  double nominal_fps() const override { return 0.0; }

 private:
  FrameLayout layout_;
  std::size_t count_ = 0;
  std::vector<std::uint8_t> pixels_;  // every frame, back to back
  std::vector<std::int64_t> timestamps_;
};

class RawContainerFrames final : public RecordedFrames {
 public:
  explicit RawContainerFrames(const std::filesystem::path& file) : container_(file) {}
  const FrameLayout& layout() const override { return container_.layout(); }
  std::size_t frames() const override { return container_.frames(); }
  const std::uint8_t* frame(std::size_t k) const override { return container_.frame(k); }
  bool has_timestamps() const override { return container_.has_timestamps(); }
  std::int64_t timestamp_ns(std::size_t k) const override { return container_.timestamp_ns(k); }
  double nominal_fps() const override { return container_.nominal_fps(); }
  void forget_through(std::size_t k) const { container_.forget_through(k); }

 private:
  RawContainer container_;
};

// Frame k as a camera delivers it, before timestamp and sequence are set.
CameraFrame recorded_frame(const RecordedFrames& recording, std::size_t k);

// A folder opens as images (only its first `first_frames`, when nonzero), anything else as a raw
// container.
std::unique_ptr<RecordedFrames> open_recording(const std::filesystem::path& path,
                                               std::size_t first_frames = 0);

// The name of the timestamps file inside an image folder.
inline constexpr const char* timestamps_file_name = "timestamps.txt";

}  // namespace rgbt::drivers
