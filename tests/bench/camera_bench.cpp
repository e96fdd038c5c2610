// Cost of the capture path per RGB-T pair at 640×480: two V4L2 streams (in-memory device),
// pairing, YUYV → BGR and Y16 → 8-bit thermal.
#include <benchmark/benchmark.h>

#include "drivers/camera/fake_v4l2_io.h"
#include "drivers/camera/frame_conversion.h"
#include "drivers/camera/frame_pairing.h"
#include "drivers/camera/v4l2_camera.h"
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

void BM_CapturePairConvert(benchmark::State& state) {
  FakeV4l2Io visible_io("/dev/video-ccd");
  FakeV4l2Io thermal_io("/dev/video-ir");
  V4l2Camera visible(visible_io);
  V4l2Camera thermal(thermal_io);
  visible.configure(camera_config("/dev/video-ccd", PixelFormat::yuyv));
  thermal.configure(camera_config("/dev/video-ir", PixelFormat::y16));
  cv::Mat bgr(480, 640, CV_8UC3);
  cv::Mat grey(480, 640, CV_8UC1);
  ThermalConverter converter;
  FramePairer pairer(20'000'000);
  visible.start();
  thermal.start();
  CameraFrame v;
  CameraFrame i;
  for (auto _ : state) {
    if (visible.next(soon(), v) != NextStatus::frame ||
        thermal.next(soon(), i) != NextStatus::frame) {
      state.SkipWithError("a stream stopped");
      break;
    }
    pairer.push_visible({v.timestamp_ns, v.sequence, v.slot});
    pairer.push_infrared({i.timestamp_ns, i.sequence, i.slot});
    to_bgr(v, bgr);
    converter.convert(i, grey);
    benchmark::DoNotOptimize(pairer.next(true));
    visible.release(v);
    thermal.release(i);
  }
  state.counters["pairs_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_CapturePairConvert)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace rgbt::drivers
