// Cost of the capture path per RGB-T pair at 640×480, YUYV → BGR and Y16 → 8-bit thermal with
// pairing: from two V4L2 streams (in-memory device), and replayed from two raw containers.
#include <benchmark/benchmark.h>

#include <array>
#include <filesystem>
#include <limits>
#include <vector>

#include "drivers/camera/fake_v4l2_io.h"
#include "drivers/camera/file_camera.h"
#include "drivers/camera/frame_conversion.h"
#include "drivers/camera/v4l2_camera.h"
#include "rig/frame_pairing.h"
#include "rt/monotonic_clock.h"

namespace rgbt::drivers {
namespace {

std::int64_t soon() { return rt::monotonic_ns() + 100'000'000; }

CameraConfig camera_config(const char* device, PixelFormat format) {
  CameraConfig config;
  config.device = device;
  config.format = format;
  return config;
}

struct Stamp {
  std::int64_t timestamp_ns = 0;
  std::uint64_t sequence = 0;
};

// Per iteration: one frame from each camera, paired as the rig's loop pairs (the closest of each
// camera's newest two) and converted. `deadline` bounds each wait.
void pair_and_convert(benchmark::State& state, Camera& visible, Camera& thermal,
                      std::int64_t (*deadline)()) {
  cv::Mat bgr(480, 640, CV_8UC3);
  cv::Mat grey(480, 640, CV_8UC1);
  ThermalConverter converter;
  std::array<Stamp, 2> ccd_stamps{};
  std::array<Stamp, 2> thermal_stamps{};
  std::uint64_t paired_ccd = ~std::uint64_t{0};
  bool second = false;  // each camera has a previous frame
  visible.start();
  thermal.start();
  CameraFrame v;
  CameraFrame i;
  for (auto _ : state) {
    if (visible.next(deadline(), v) != NextStatus::frame ||
        thermal.next(deadline(), i) != NextStatus::frame) {
      state.SkipWithError("a stream stopped");
      break;
    }
    ccd_stamps = {Stamp{v.timestamp_ns, v.sequence}, ccd_stamps[0]};
    thermal_stamps = {Stamp{i.timestamp_ns, i.sequence}, thermal_stamps[0]};
    const rig::FramePair<Stamp> pair = rig::closest_pair<Stamp>(
        {&ccd_stamps[0], second ? &ccd_stamps[1] : nullptr},
        {&thermal_stamps[0], second ? &thermal_stamps[1] : nullptr}, paired_ccd);
    second = true;
    paired_ccd = pair.visible->sequence;
    benchmark::DoNotOptimize(pair);
    to_bgr(v, bgr);
    converter.convert(i, grey);
    visible.release(v);
    thermal.release(i);
  }
  state.counters["pairs_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_CapturePairConvert(benchmark::State& state) {
  convert_on_calling_thread();
  FakeV4l2Io visible_io("/dev/video-ccd");
  FakeV4l2Io thermal_io("/dev/video-ir");
  V4l2Camera visible(visible_io);
  V4l2Camera thermal(thermal_io);
  visible.configure(camera_config("/dev/video-ccd", PixelFormat::yuyv));
  thermal.configure(camera_config("/dev/video-ir", PixelFormat::y16));
  pair_and_convert(state, visible, thermal, soon);
}
BENCHMARK(BM_CapturePairConvert)->Unit(benchmark::kMicrosecond);

// 30 frames at 30 Hz of a moving gradient, in the temporary directory.
std::filesystem::path write_container(const char* name, PixelFormat format) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() / name;
  const FrameLayout layout{640, 480, format, 640 * 2};
  RawContainerWriter writer(file, layout, true, 30.0);
  std::vector<std::uint8_t> pixels(layout.frame_bytes());
  for (int k = 0; k < 30; ++k) {
    for (std::size_t i = 0; i < pixels.size(); ++i)
      pixels[i] = static_cast<std::uint8_t>((i / 7 + static_cast<std::size_t>(k) * 3) & 0xff);
    writer.append(pixels.data(), k * 33'333'333LL);
  }
  writer.finish();
  return file;
}

std::int64_t never() { return std::numeric_limits<std::int64_t>::max(); }

void BM_ReplayPairConvert(benchmark::State& state) {
  convert_on_calling_thread();
  rt::VirtualClock clock;
  FileCameraOptions options;
  options.loop = true;
  FileCamera visible(options, clock);
  FileCamera thermal(options, clock);
  visible.configure(camera_config(
      write_container("rgbt-bench-ccd.rgbtraw", PixelFormat::yuyv).c_str(), PixelFormat::yuyv));
  thermal.configure(camera_config(
      write_container("rgbt-bench-ir.rgbtraw", PixelFormat::y16).c_str(), PixelFormat::y16));
  pair_and_convert(state, visible, thermal, never);
}
BENCHMARK(BM_ReplayPairConvert)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace rgbt::drivers
