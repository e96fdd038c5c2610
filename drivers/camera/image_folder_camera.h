// A file-backed camera: an image folder (RGBT234 layout or any sorted folder) decoded once at
// configure(), then served frame by frame at a nominal rate, or as fast as asked.
#pragma once

#include <filesystem>
#include <vector>

#include "drivers/camera/camera.h"

namespace rgbt::drivers {

struct ImageFolderOptions {
  double fps = 30.0;   // 0: as fast as the consumer asks (replay on a virtual clock)
  bool loop = false;   // at the end: start again, or report `lost` from then on
  int drop_every = 0;  // fault: skip every Nth frame, as a driver that drops them
};

class ImageFolderCamera final : public Camera {
 public:
  explicit ImageFolderCamera(ImageFolderOptions options = {});

  // `config.device` is the folder. Colour images are served as BGR24, 8-bit grey as GREY,
  // 16-bit grey as Y16. Throws std::runtime_error naming the file for an unreadable image or
  // one whose size or type differs from the first.
  void configure(const CameraConfig& config) override;
  const CameraConfig& granted() const override { return granted_; }
  void start() override;
  NextStatus next(std::int64_t deadline_ns, CameraFrame& frame) override;
  void release(const CameraFrame&) override {}
  void stop() override { streaming_ = false; }
  const CameraCounters& counters() const override { return counters_; }

  std::size_t frames() const { return frame_count_; }

 private:
  ImageFolderOptions options_;
  CameraConfig granted_;
  std::vector<std::uint8_t> pixels_;  // every frame, back to back
  std::size_t frame_bytes_ = 0;
  std::uint32_t stride_ = 0;
  std::size_t frame_count_ = 0;
  bool streaming_ = false;
  std::size_t position_ = 0;  // frames served or skipped since start
  std::int64_t start_ns_ = 0;
  CameraCounters counters_;
};

}  // namespace rgbt::drivers
