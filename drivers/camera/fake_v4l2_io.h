// A V4L2 capture device in memory that keeps the kernel's contract and misbehaves on demand, so
// the real backend's code runs in tests and hardware-in-the-loop replay.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "drivers/camera/v4l2_io.h"

namespace rgbt::drivers {

// Each fault names the frames (1-based count of frames the device has produced) it hits.
struct FakeV4l2Faults {
  bool paced = false;             // frames become ready at the negotiated rate, as a sensor's do
  int max_width = 1920;           // S_FMT clamps larger sizes…
  int width_multiple = 1;         // …and rounds width down to a multiple of this
  int line_padding = 0;           // bytes the driver adds to every line (< 0: lines too short)
  std::uint32_t max_buffers = 8;  // REQBUFS grants at most this many
  int short_frame_every = 0;      // bytesused a quarter of sizeimage
  int error_flag_every = 0;       // V4L2_BUF_FLAG_ERROR set
  int sequence_jump_at = 0;       // sequence skips `sequence_jump` numbers at this frame
  std::uint32_t sequence_jump = 0;
  bool never_set_sequence = false;   // sequence stays 0
  bool realtime_timestamps = false;  // no V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC
  int poll_timeout_every = 0;        // poll reports nothing ready before this frame
  int eintr_storm = 0;               // every poll and ioctl first fails this many times with EINTR
  int unplug_at = 0;                 // ENODEV from this frame on…
  int replug_after_opens = 0;        // …until this many failed opens have passed
};

class FakeV4l2Io final : public V4l2Io {
 public:
  explicit FakeV4l2Io(std::string path, FakeV4l2Faults faults = {});

  int open(const char* path, int flags) override;
  int close(int fd) override;
  int ioctl(int fd, unsigned long request, void* argument) override;
  void* mmap(std::size_t length, int fd, off_t offset) override;
  int munmap(void* address, std::size_t length) override;
  int poll(int fd, int timeout_ms) override;

  int produced() const { return produced_; }
  int open_descriptors() const { return open_ ? 1 : 0; }
  int mapped_buffers() const { return mapped_; }

 private:
  static constexpr int descriptor = 42;

  bool storm();
  bool unplugged() const;
  int fail(int error);
  int set_format(void* argument);
  int request_buffers(void* argument);
  int query_buffer(void* argument);
  int queue(void* argument);
  int dequeue(void* argument);
  void fill(std::uint32_t index);
  std::int64_t ready_at_ns() const;
  void drop_frames_that_found_no_buffer();

  std::string path_;
  FakeV4l2Faults faults_;
  bool open_ = false;
  bool streaming_ = false;
  bool unplugged_ = false;
  int failed_opens_ = 0;
  int storm_left_ = 0;
  std::uint32_t width_ = 640;
  std::uint32_t height_ = 480;
  std::uint32_t fourcc_ = 0;
  std::uint32_t bytes_per_pixel_ = 2;
  std::uint32_t bytes_per_line_ = 0;
  std::uint32_t image_size_ = 0;
  std::vector<std::vector<std::uint8_t>> buffers_;
  // Queued buffer indices in order: a ring, so streaming allocates nothing.
  std::array<std::uint32_t, 32> queued_{};
  std::array<std::int64_t, 32> queued_at_ns_{};  // by buffer index: when it was last queued
  std::size_t queue_head_ = 0;
  std::size_t queue_size_ = 0;
  int timed_out_frame_ = 0;
  int mapped_ = 0;
  int produced_ = 0;
  std::uint32_t sequence_ = 0;
  std::uint32_t fps_ = 30;
  std::int64_t stream_start_ns_ = 0;
};

// The system calls for a device path: the kernel's, or for "fake" the in-memory device paced
// like a sensor (dry runs of the real backend without a camera).
std::unique_ptr<V4l2Io> v4l2_io_for(const std::string& device);

}  // namespace rgbt::drivers
