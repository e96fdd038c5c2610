// Fuzz target: V4L2 format negotiation and streaming through the fake device. The input asks
// for a format, sets the fake's faults, and makes its driver answer S_FMT, QUERYBUF and DQBUF
// with other numbers than it holds, as a buggy driver might; the frames granted are converted as
// the rig converts them.
#include <linux/videodev2.h>

#include <array>
#include <opencv2/core.hpp>
#include <stdexcept>

#include "drivers/camera/fake_v4l2_io.h"
#include "drivers/camera/frame_conversion.h"
#include "drivers/camera/v4l2_camera.h"
#include "rt/monotonic_clock.h"
#include "tests/fuzz/fuzz_input.h"

namespace {
namespace drivers = rgbt::drivers;
constexpr const char* device = "/dev/video-fuzz";

// The fake device, with answers the input rewrites: a driver trusted no further than checked.
class MisreportingDriver final : public drivers::V4l2Io {
 public:
  MisreportingDriver(drivers::FakeV4l2Faults faults, rgbt::fuzz::FuzzBytes& in)
      : fake_(device, faults),
        format_lie_(in.take<std::uint8_t>()),
        bytes_per_line_(in.take<std::uint32_t>()),
        image_size_(in.take<std::uint32_t>()),
        length_lie_(in.take<std::uint32_t>()),
        used_lie_(in.take<std::uint32_t>()),
        index_lie_(in.take<std::uint8_t>()) {}

  int open(const char* path, int flags) override { return fake_.open(path, flags); }
  int close(int fd) override { return fake_.close(fd); }
  int ioctl(int fd, unsigned long request, void* argument) override {
    const int result = fake_.ioctl(fd, request, argument);
    if (result != 0) return result;
    if (request == VIDIOC_S_FMT) {
      v4l2_pix_format& pix = static_cast<v4l2_format*>(argument)->fmt.pix;
      if (format_lie_ & 1) pix.bytesperline = bytes_per_line_;
      if (format_lie_ & 2) pix.sizeimage = image_size_;
      if (format_lie_ & 4) pix.width ^= bytes_per_line_ >> 20;
      if (format_lie_ & 8) pix.height ^= image_size_ >> 20;
    } else if (request == VIDIOC_QUERYBUF && (format_lie_ & 16)) {
      static_cast<v4l2_buffer*>(argument)->length = length_lie_;
    } else if (request == VIDIOC_DQBUF) {
      auto* buffer = static_cast<v4l2_buffer*>(argument);
      if (format_lie_ & 32) buffer->bytesused = used_lie_;
      if (format_lie_ & 64) buffer->index ^= index_lie_;
    }
    return 0;
  }
  void* mmap(std::size_t length, int fd, off_t offset) override {
    return fake_.mmap(length, fd, offset);
  }
  int munmap(void* address, std::size_t length) override { return fake_.munmap(address, length); }
  int poll(int fd, int timeout_ms) override { return fake_.poll(fd, timeout_ms); }

 private:
  drivers::FakeV4l2Io fake_;
  std::uint8_t format_lie_;
  std::uint32_t bytes_per_line_;
  std::uint32_t image_size_;
  std::uint32_t length_lie_;
  std::uint32_t used_lie_;
  std::uint8_t index_lie_;
};

constexpr std::array<drivers::PixelFormat, 7> formats = {
    drivers::PixelFormat::yuyv, drivers::PixelFormat::uyvy, drivers::PixelFormat::mjpeg,
    drivers::PixelFormat::grey, drivers::PixelFormat::y16,  drivers::PixelFormat::rgb24,
    drivers::PixelFormat::bgr24};

void convert(const drivers::CameraFrame& frame, cv::Mat& bgr, cv::Mat& grey,
             drivers::ThermalConverter& thermal) {
  if (frame.format == drivers::PixelFormat::y16 || frame.format == drivers::PixelFormat::grey)
    thermal.convert(frame, grey);
  else
    drivers::to_bgr(frame, bgr);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  rgbt::fuzz::FuzzBytes in(data, size);
  drivers::CameraConfig asked;
  asked.device = device;
  // Sizes up to 511 keep a case fast (the fake fills every buffer it grants); the driver's own
  // clamp is fuzzed through max_width, and larger sizes through the misreported ones.
  asked.width = in.take<std::int16_t>() % 512;
  asked.height = in.take<std::int16_t>() % 512;
  asked.format = formats[in.take<std::uint8_t>() % formats.size()];
  asked.fps = in.take<std::int8_t>();
  asked.buffers = in.take<std::int8_t>();
  drivers::FakeV4l2Faults faults;
  faults.max_width = in.take<std::int16_t>() % 512;
  faults.width_multiple = in.take<std::int8_t>();
  faults.line_padding = in.take<std::int8_t>();
  faults.max_buffers = in.take<std::uint8_t>() % 40;
  faults.short_frame_every = in.take<std::uint8_t>() % 4;
  faults.error_flag_every = in.take<std::uint8_t>() % 4;
  faults.sequence_jump_at = in.take<std::uint8_t>() % 4;
  faults.sequence_jump = in.take<std::uint32_t>();
  faults.never_set_sequence = (in.take<std::uint8_t>() & 1) != 0;
  faults.eintr_storm = in.take<std::uint8_t>() % 3;
  MisreportingDriver driver(faults, in);
  drivers::V4l2Camera camera(driver);
  try {
    camera.configure(asked);
    camera.start();
  } catch (const std::runtime_error&) {
    return 0;  // refused with a message naming the device and the step
  }
  const drivers::CameraConfig& granted = camera.granted();
  cv::Mat bgr(granted.height, granted.width, CV_8UC3);
  cv::Mat grey(granted.height, granted.width, CV_8UC1);
  drivers::ThermalConverter thermal;
  for (int k = 0; k < 4; ++k) {
    drivers::CameraFrame frame;
    if (camera.next(rgbt::rt::monotonic_ns() + 2'000'000, frame) != drivers::NextStatus::frame)
      continue;
    try {
      convert(frame, bgr, grey, thermal);
    } catch (const std::runtime_error&) {
      // a frame refused with a message (too few bytes, corrupt MJPEG)
    }
    camera.release(frame);
  }
  return 0;
}
