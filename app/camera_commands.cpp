// `rgbt-rig cameras` lists V4L2 capture devices; `rgbt-rig camera-test` measures one's stream.
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <vector>

#include "app/commands.h"
#include "drivers/camera/fake_v4l2_io.h"
#include "drivers/camera/v4l2_camera.h"
#include "drivers/camera/v4l2_devices.h"
#include "rt/monotonic_clock.h"

namespace rgbt::app {
namespace {

using drivers::PixelFormat;

// `--device fake` streams from the in-memory device, paced like a sensor.
constexpr const char* fake_device = "fake";
constexpr int histogram_bucket_ms = 2;
constexpr int histogram_buckets = 50;

std::unique_ptr<drivers::V4l2Io> io_for(const std::string& device) {
  if (device != fake_device) return std::make_unique<drivers::LinuxV4l2Io>();
  drivers::FakeV4l2Faults paced;
  paced.paced = true;
  return std::make_unique<drivers::FakeV4l2Io>(fake_device, paced);
}

void list_cameras() {
  drivers::LinuxV4l2Io io;
  const std::vector<std::string> paths = drivers::video_device_paths();
  const std::vector<drivers::DeviceDescription> devices = drivers::describe_devices(io, paths);
  if (devices.empty()) {
    throw std::runtime_error("no V4L2 capture device on this machine (looked at " +
                             std::to_string(paths.size()) + " /dev/video* nodes)");
  }
  for (const drivers::DeviceDescription& device : devices) {
    std::cout << device.path << ": " << device.card << " (" << device.driver << ", " << device.bus
              << ")\n";
    for (const drivers::FormatDescription& format : device.formats) {
      std::cout << "  " << format.fourcc << "  " << format.description << "\n";
      for (const drivers::FrameSizeRates& size : format.sizes) {
        std::cout << "    " << size.width << "x" << size.height;
        for (std::size_t i = 0; i < size.fps.size(); ++i) {
          std::cout << (i == 0 ? " @ " : ", ") << size.fps[i];
        }
        std::cout << (size.fps.empty() ? "\n" : " fps\n");
      }
    }
  }
}

struct CameraTestOptions {
  drivers::CameraConfig config;
  std::string format = "YUYV";
  double seconds = 5.0;
};

PixelFormat format_named(const std::string& name) {
  for (const PixelFormat f :
       {PixelFormat::yuyv, PixelFormat::uyvy, PixelFormat::mjpeg, PixelFormat::grey,
        PixelFormat::y16, PixelFormat::rgb24, PixelFormat::bgr24}) {
    if (drivers::to_string(f) == name || drivers::to_string(f) == name + " ") return f;
  }
  throw std::invalid_argument("unknown pixel format \"" + name +
                              "\": YUYV, UYVY, MJPG, GREY, Y16, RGB3, BGR3");
}

void print_report(const drivers::V4l2Camera& camera, const std::vector<double>& intervals_ms,
                  double elapsed_s) {
  const drivers::CameraCounters& c = camera.counters();
  double mean = 0.0;
  for (double v : intervals_ms) mean += v / static_cast<double>(intervals_ms.size());
  double variance = 0.0;
  for (double v : intervals_ms)
    variance += (v - mean) * (v - mean) / static_cast<double>(intervals_ms.size());
  const drivers::CameraConfig& g = camera.granted();
  std::cout << std::fixed << std::setprecision(2) << g.device << ": " << g.width << "x" << g.height
            << " " << drivers::to_string(g.format) << " @ " << g.fps << " fps asked, " << g.buffers
            << " buffers\n"
            << "frames " << c.delivered << " in " << elapsed_s
            << " s = " << (elapsed_s > 0 ? static_cast<double>(c.delivered) / elapsed_s : 0.0)
            << " fps; dropped " << c.dropped << ", timed out " << c.timed_out << ", errors "
            << c.errored << ", reopened " << c.reopened << "\n"
            << "interval mean " << mean << " ms, jitter (std) " << std::sqrt(variance) << " ms\n";
  if (camera.sequence_unreliable())
    std::cout << "note: the driver never sets sequence numbers: drops are not countable\n";
  if (camera.stamped_at_dequeue())
    std::cout << "note: timestamps are not CLOCK_MONOTONIC: stamped at dequeue\n";
  std::vector<int> histogram(histogram_buckets + 1, 0);
  for (double v : intervals_ms) {
    ++histogram[static_cast<std::size_t>(
        std::min(histogram_buckets, static_cast<int>(v / histogram_bucket_ms)))];
  }
  const int peak = *std::max_element(histogram.begin(), histogram.end());
  for (int b = 0; b <= histogram_buckets; ++b) {
    if (histogram[static_cast<std::size_t>(b)] == 0) continue;
    std::cout << std::setw(5) << b * histogram_bucket_ms
              << (b == histogram_buckets ? "+ ms " : " ms  ") << std::setw(6)
              << histogram[static_cast<std::size_t>(b)] << " "
              << std::string(static_cast<std::size_t>(40 * histogram[static_cast<std::size_t>(b)] /
                                                      std::max(peak, 1)),
                             '#')
              << "\n";
  }
}

void test_camera(CameraTestOptions options) {
  options.config.format = format_named(options.format);
  const std::unique_ptr<drivers::V4l2Io> io = io_for(options.config.device);
  drivers::V4l2Camera camera(*io);
  camera.configure(options.config);
  std::vector<double> intervals_ms;
  intervals_ms.reserve(static_cast<std::size_t>(options.seconds * 1000.0) + 16);
  camera.start();
  const std::int64_t start = rt::monotonic_ns();
  const std::int64_t end = start + static_cast<std::int64_t>(options.seconds * 1e9);
  std::int64_t last = 0;
  drivers::CameraFrame frame;
  while (rt::monotonic_ns() < end) {
    const drivers::NextStatus status =
        camera.next(std::min(end, rt::monotonic_ns() + 1'000'000'000), frame);
    if (status != drivers::NextStatus::frame) continue;
    if (last != 0) intervals_ms.push_back(static_cast<double>(frame.timestamp_ns - last) / 1e6);
    last = frame.timestamp_ns;
    camera.release(frame);
  }
  camera.stop();
  print_report(camera, intervals_ms, static_cast<double>(rt::monotonic_ns() - start) / 1e9);
}

}  // namespace

void add_camera_commands(CLI::App& app) {
  app.add_subcommand("cameras", "List V4L2 capture devices with formats, sizes and rates")
      ->callback(list_cameras);
  auto options = std::make_shared<CameraTestOptions>();
  CLI::App* test =
      app.add_subcommand("camera-test", "Stream from one camera and report fps, drops and jitter");
  test->add_option("--device", options->config.device,
                   "/dev/videoN, or \"fake\" for the in-memory device")
      ->required();
  test->add_option("--seconds", options->seconds, "How long to stream")->capture_default_str();
  test->add_option("--width", options->config.width, "Width asked for")->capture_default_str();
  test->add_option("--height", options->config.height, "Height asked for")->capture_default_str();
  test->add_option("--fps", options->config.fps, "Frame rate asked for")->capture_default_str();
  test->add_option("--format", options->format, "YUYV, UYVY, MJPG, GREY, Y16, RGB3 or BGR3")
      ->capture_default_str();
  test->callback([options] { test_camera(*options); });
}

}  // namespace rgbt::app
