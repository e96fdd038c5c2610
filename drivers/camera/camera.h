// The camera seam: one interface for the V4L2 cameras and their file-backed stand-ins.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "base/image_header.h"
#include "drivers/camera/pixel_format.h"

namespace rgbt::drivers {

// The largest frame side the rig takes from a driver or a file (base/image_header.h).
inline constexpr std::uint32_t max_frame_side = base::max_image_side;
// Timestamps are CLOCK_MONOTONIC nanoseconds: a recorded one lies within 0 to 2^60 (36 years of
// uptime), which keeps every span, lap and offset a replay computes from them inside 64 bits.
inline constexpr std::int64_t max_timestamp_ns = std::int64_t{1} << 60;

// How a device carries its band: in frames of the band's own size and format (`plain`), or as
// YUYV frames twice the band's height with a picture above and the band's 16-bit counts below
// (`counts_below_picture`, as many 256 × 192 USB thermal cores send them; counts_camera.h).
enum class FramePacking { plain, counts_below_picture };

struct CameraConfig {
  std::string device;  // /dev/videoN, or a fake's source
  int width = 640;     // the band's, whatever the packing
  int height = 480;
  PixelFormat format = PixelFormat::yuyv;
  int fps = 30;
  int buffers = 4;  // asked for; the driver may grant another count
  FramePacking packing = FramePacking::plain;
};

// The focal length in pixels of a pinhole camera `width_px` wide with this horizontal field of
// view: what turns a pixel offset into a bearing.
inline double focal_length_px(int width_px, double hfov_deg) {
  return width_px / 2.0 / std::tan(hfov_deg / 2.0 * std::numbers::pi / 180.0);
}

// CameraFrame::flags.
namespace frame_flags {
inline constexpr std::uint32_t stamped_at_dequeue = 1u << 0;  // no CLOCK_MONOTONIC from the driver
inline constexpr std::uint32_t after_gap = 1u << 1;           // frames were lost just before it
inline constexpr std::uint32_t injected_fault = 1u << 2;      // damaged on purpose by a fake
}  // namespace frame_flags

// One delivered frame, in a slot the camera owns until release().
struct CameraFrame {
  const std::uint8_t* data = nullptr;
  std::uint32_t bytes = 0;  // bytes the driver filled
  int width = 0;
  int height = 0;
  std::uint32_t stride = 0;  // bytes per line as the driver set it
  PixelFormat format = PixelFormat::yuyv;
  std::int64_t timestamp_ns = 0;  // CLOCK_MONOTONIC
  std::uint64_t sequence = 0;     // from the first frame of this stream
  std::uint32_t flags = 0;        // frame_flags
  int slot = -1;
};

struct CameraCounters {
  std::uint64_t delivered = 0;
  std::uint64_t dropped = 0;    // gaps in the sequence, error-flagged and short frames
  std::uint64_t errored = 0;    // failed calls other than timeouts
  std::uint64_t timed_out = 0;  // waits that reached their deadline
  std::uint64_t reopened = 0;
};

// Whether frames were dropped since the last delivery; `seen` follows the drop count.
inline bool gap_since(const CameraCounters& counters, std::uint64_t& seen) {
  const bool gap = counters.dropped != seen;
  seen = counters.dropped;
  return gap;
}

enum class NextStatus { frame, timeout, lost };

class Camera {
 public:
  virtual ~Camera() = default;

  // Opens and negotiates; the format actually granted is readable afterwards.
  virtual void configure(const CameraConfig& config) = 0;
  virtual const CameraConfig& granted() const = 0;
  virtual void start() = 0;
  // Waits until `deadline_ns` (CLOCK_MONOTONIC) for a frame. `frame` is valid until release().
  virtual NextStatus next(std::int64_t deadline_ns, CameraFrame& frame) = 0;
  virtual void release(const CameraFrame& frame) = 0;
  virtual void stop() = 0;
  virtual const CameraCounters& counters() const = 0;
  // Which camera this is, as a calibration records it: a V4L2 device's card and bus, a
  // recording's path, a simulated band. Valid after configure().
  virtual std::string identity() const = 0;
  // What the camera's driver leaves out that an operator should know (sequence numbers that
  // never count, timestamps not on CLOCK_MONOTONIC), once it has streamed; none by default.
  virtual std::vector<std::string> notes() const { return {}; }
};

}  // namespace rgbt::drivers
