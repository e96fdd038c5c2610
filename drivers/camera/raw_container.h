// The raw frame container: fixed-size camera frames back to back behind a small header, read
// through mmap so replay decodes nothing per frame. docs/raw-container.md gives the layout.
#pragma once

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "drivers/camera/camera.h"

namespace rgbt::drivers {

// The shape of every frame in a recording.
struct FrameLayout {
  int width = 0;
  int height = 0;
  PixelFormat format = PixelFormat::yuyv;
  std::uint32_t stride = 0;  // bytes per line, padding included
  std::size_t frame_bytes() const { return static_cast<std::size_t>(stride) * height; }
};

// A read-only view of a container file. Throws std::runtime_error naming the file (and the
// field or frame at fault) for a wrong magic, an unknown version or format, sizes out of range,
// a frame count the file cannot hold, and timestamps out of range or running backwards. Every
// frame it serves lies inside the mapping.
class RawContainer {
 public:
  explicit RawContainer(const std::filesystem::path& file);
  ~RawContainer();
  RawContainer(const RawContainer&) = delete;
  RawContainer& operator=(const RawContainer&) = delete;

  const FrameLayout& layout() const { return layout_; }
  std::size_t frames() const { return frames_; }
  double nominal_fps() const { return nominal_fps_; }  // 0 when the recording gave none
  bool has_timestamps() const { return has_timestamps_; }
  // True when the writer never finished (a killed capture): the whole frames are served.
  bool unfinished() const { return unfinished_; }
  const std::uint8_t* frame(std::size_t k) const;
  std::int64_t timestamp_ns(std::size_t k) const;  // only when has_timestamps()
  // Lets the kernel drop the pages of frames up to k from memory (read from the file again if
  // asked for): one pass over a recording larger than memory keeps about a frame resident.
  void forget_through(std::size_t k) const;

 private:
  void read_header();

  std::string name_;
  FrameLayout layout_;
  std::size_t frames_ = 0;
  std::size_t record_bytes_ = 0;
  double nominal_fps_ = 0.0;
  bool has_timestamps_ = false;
  bool unfinished_ = false;
  const std::uint8_t* map_ = nullptr;
  const std::uint8_t* records_ = nullptr;
  std::size_t map_bytes_ = 0;
};

// Writes a container frame by frame. The header says "unfinished" until finish(), so a capture
// cut short by a crash leaves every complete frame readable.
class RawContainerWriter {
 public:
  RawContainerWriter(const std::filesystem::path& file, const FrameLayout& layout,
                     bool with_timestamps, double nominal_fps);
  ~RawContainerWriter();
  RawContainerWriter(const RawContainerWriter&) = delete;
  RawContainerWriter& operator=(const RawContainerWriter&) = delete;

  // `pixels` holds layout.frame_bytes() bytes; `timestamp_ns` is ignored without timestamps.
  void append(const std::uint8_t* pixels, std::int64_t timestamp_ns);
  // Writes the frame count and flushes to disk; throws on a write error (disk full).
  void finish();
  std::size_t frames() const { return frames_; }

 private:
  void write_all(const void* bytes, std::size_t count);

  std::string name_;
  FrameLayout layout_;
  bool with_timestamps_;
  std::FILE* file_ = nullptr;
  std::size_t frames_ = 0;
};

}  // namespace rgbt::drivers
