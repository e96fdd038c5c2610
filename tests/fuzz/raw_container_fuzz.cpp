// Fuzz target: a raw frame container file. Whatever the reader accepts must serve exactly the
// file's own bytes at the places docs/raw-container.md gives; then a file-backed camera serves
// and converts its frames as camera-test and replay do.
#include <algorithm>
#include <cstdlib>
#include <opencv2/core.hpp>
#include <stdexcept>

#include "drivers/camera/file_camera.h"
#include "drivers/camera/frame_conversion.h"
#include "drivers/camera/raw_container.h"
#include "rt/clock.h"
#include "tests/fuzz/fuzz_input.h"

namespace {
namespace drivers = rgbt::drivers;

template <typename T>
T field(const std::uint8_t* data, std::size_t at) {
  T value = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) value |= static_cast<T>(T{data[at + i]} << (8 * i));
  return value;
}

// The container's frames against the file's bytes: an accepted frame outside the file, or other
// bytes than the file holds there, is a reader fault even where no sanitizer sees it (a mapping
// is not instrumented).
void check_frames_are_the_files(const drivers::RawContainer& container, const std::uint8_t* data,
                                std::size_t size) {
  const auto header = field<std::uint32_t>(data, 12);
  const std::size_t frame_bytes = container.layout().frame_bytes();
  const std::size_t stamp = container.has_timestamps() ? 8 : 0;
  const std::size_t record = (stamp + frame_bytes + 7) / 8 * 8;
  for (std::size_t k = 0; k < container.frames(); ++k) {
    const std::size_t at = header + k * record + stamp;
    if (at + frame_bytes > size || std::memcmp(container.frame(k), data + at, frame_bytes) != 0)
      std::abort();
  }
}

void serve(const std::string& file, drivers::FileCameraOptions options) {
  rgbt::rt::VirtualClock clock;
  drivers::FileCamera camera(options, clock);
  drivers::CameraConfig config;
  config.device = file;
  camera.configure(config);
  const drivers::CameraConfig& granted = camera.granted();
  cv::Mat bgr(granted.height, granted.width, CV_8UC3);
  cv::Mat grey(granted.height, granted.width, CV_8UC1);
  drivers::ThermalConverter thermal;
  camera.start();
  const std::size_t asks = std::min<std::size_t>(2 * camera.frames() + 2, 40);
  for (std::size_t k = 0; k < asks; ++k) {
    drivers::CameraFrame frame;
    // A deadline of a cycle, as the rig loop gives: with every frame dropped, none ever comes.
    if (camera.next(clock.now_ns() + 10'000'000, frame) != drivers::NextStatus::frame) continue;
    if (frame.format == drivers::PixelFormat::y16 || frame.format == drivers::PixelFormat::grey)
      thermal.convert(frame, grey);
    else
      drivers::to_bgr(frame, bgr);
    camera.release(frame);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path file = rgbt::fuzz::fresh_scratch_folder() / "frames.rgbtraw";
  rgbt::fuzz::write_bytes(file, {reinterpret_cast<const char*>(data), size});
  try {
    const drivers::RawContainer container(file);
    check_frames_are_the_files(container, data, size);
  } catch (const std::runtime_error&) {
    return 0;  // refused with a message: the reader's answer to a bad file
  }
  // The last header byte (reserved, unread by the reader) chooses how the camera serves it.
  const std::uint8_t how = data[63];
  drivers::FileCameraOptions options;
  options.loop = (how & 1) != 0;
  options.pacing = (how & 2) != 0 ? drivers::Pacing::nominal : drivers::Pacing::recorded;
  options.faults.corrupt_every = (how >> 2) & 3;
  options.faults.drop_every = (how >> 4) & 3;
  options.faults.stall_every = (how >> 6) & 3;
  options.faults.stall_ms = 50.0;
  try {
    serve(file.string(), options);
  } catch (const std::runtime_error&) {
    // an empty recording: refused with a message
  }
  return 0;
}
