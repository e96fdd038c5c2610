// A V4L2 capture device: format negotiation, mmap streaming, frame accounting and recovery.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "drivers/camera/camera.h"
#include "drivers/camera/v4l2_io.h"

namespace rgbt::drivers {

class V4l2Camera final : public Camera {
 public:
  static constexpr int max_buffers = 16;

  explicit V4l2Camera(V4l2Io& io);
  // Owning the seam it talks through (open_camera's).
  explicit V4l2Camera(std::unique_ptr<V4l2Io> io);
  ~V4l2Camera() override;
  V4l2Camera(const V4l2Camera&) = delete;
  V4l2Camera& operator=(const V4l2Camera&) = delete;

  // Throws std::runtime_error naming the device and the step that failed.
  void configure(const CameraConfig& config) override;
  const CameraConfig& granted() const override { return granted_; }
  void start() override;
  NextStatus next(std::int64_t deadline_ns, CameraFrame& frame) override;
  void release(const CameraFrame& frame) override;
  void stop() override;
  const CameraCounters& counters() const override { return counters_; }
  std::string identity() const override { return identity_; }

  std::uint32_t bytes_per_line() const { return bytes_per_line_; }
  std::uint32_t image_size() const { return image_size_; }
  // Set when the driver never fills in sequence numbers: drops are then not countable.
  std::vector<std::string> notes() const override;
  bool sequence_unreliable() const { return sequence_unreliable_; }
  // Set when buffers lack V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC: frames are stamped at dequeue.
  bool stamped_at_dequeue() const { return stamped_at_dequeue_; }

 private:
  struct Mapping {
    void* address = nullptr;
    std::size_t length = 0;
  };

  int xioctl(unsigned long request, void* argument);
  void open_and_negotiate();
  void map_buffers();
  void queue_all();
  void close_device();
  bool try_reopen(std::int64_t now_ns);
  NextStatus lose_device(std::int64_t now_ns);
  void account(std::uint32_t sequence);

  std::unique_ptr<V4l2Io> owned_io_;  // null when the caller owns the seam
  V4l2Io& io_;
  CameraConfig requested_;
  CameraConfig granted_;
  int fd_ = -1;
  bool streaming_ = false;
  int buffer_count_ = 0;
  std::array<Mapping, max_buffers> mappings_{};
  std::uint32_t bytes_per_line_ = 0;
  std::uint32_t image_size_ = 0;
  CameraCounters counters_;
  std::string identity_;
  std::uint64_t dropped_at_delivery_ = 0;
  bool first_frame_ = true;
  std::uint32_t first_sequence_ = 0;
  std::uint32_t last_sequence_ = 0;
  std::uint64_t local_sequence_ = 0;
  bool sequence_unreliable_ = false;
  bool stamped_at_dequeue_ = false;
  bool lost_ = false;
  std::int64_t retry_at_ns_ = 0;
  std::int64_t backoff_ns_ = 0;
};

}  // namespace rgbt::drivers
