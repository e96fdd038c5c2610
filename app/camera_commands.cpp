// `rgbt-rig cameras` lists V4L2 capture devices and the camera profiles each can run;
// `rgbt-rig camera-test` measures one's stream (a V4L2 device, the in-memory fake, or a
// file-backed camera with faults).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <vector>

#include "app/camera_profiles.h"
#include "app/commands.h"
#include "drivers/camera/file_camera.h"
#include "drivers/camera/open_camera.h"
#include "rt/monotonic_clock.h"

namespace rgbt::app {
namespace {

constexpr int histogram_bucket_ms = 2;
constexpr int histogram_buckets = 50;

void print_formats(const drivers::DeviceDescription& device) {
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

void print_profiles(const drivers::DeviceDescription& device,
                    const std::vector<CameraProfile>& profiles,
                    const std::filesystem::path& folder) {
  for (const CameraProfile& profile : profiles_for(device, profiles)) {
    std::cout << "  profile: " << profile.name << " (" << profile.role << ", "
              << (folder / (profile.name + ".yaml")).string()
              << "): copy its cameras block into the rig's configuration\n";
  }
}

void list_cameras(const std::filesystem::path& profile_folder) {
  const std::vector<CameraProfile> profiles =
      profile_folder.empty() ? std::vector<CameraProfile>{} : load_camera_profiles(profile_folder);
  const std::vector<std::string> paths = drivers::video_device_paths();
  const std::vector<drivers::DeviceDescription> devices = drivers::list_capture_devices(paths);
  if (devices.empty()) {
    throw std::runtime_error("no V4L2 capture device on this machine (looked at " +
                             std::to_string(paths.size()) + " /dev/video* nodes)");
  }
  for (const drivers::DeviceDescription& device : devices) {
    std::cout << device.path << ": " << device.card << " (" << device.driver << ", " << device.bus
              << ")\n";
    print_formats(device);
    print_profiles(device, profiles, profile_folder);
  }
}

struct CameraTestOptions {
  drivers::CameraConfig config;
  std::string format = "YUYV";
  double seconds = 5.0;
  std::string faults;  // file-backed cameras only
  bool loop = false;
};

// A path that exists is a recording (image folder or raw container) served by a file camera.
bool is_recording(const std::string& device) {
  return device.rfind("/dev/", 0) != 0 && std::filesystem::exists(device);
}

// The rate is the one the driver granted: drivers grant only rates they list (vivid: at most 25 fps
// at 640x480), and say so only in what S_PARM returns.
void print_report(const drivers::Camera& camera, int asked_fps,
                  const std::vector<double>& intervals_ms, double elapsed_s) {
  const drivers::CameraCounters& c = camera.counters();
  double mean = 0.0;
  for (double v : intervals_ms) mean += v / static_cast<double>(intervals_ms.size());
  double variance = 0.0;
  for (double v : intervals_ms)
    variance += (v - mean) * (v - mean) / static_cast<double>(intervals_ms.size());
  const drivers::CameraConfig& g = camera.granted();
  std::cout << std::fixed << std::setprecision(2) << g.device << ": " << g.width << "x" << g.height
            << " " << drivers::to_string(g.format) << " @ " << g.fps << " fps"
            << (g.fps != asked_fps ? " (" + std::to_string(asked_fps) + " asked)" : std::string())
            << ", " << g.buffers << " buffers\n"
            << "frames " << c.delivered << " in " << elapsed_s
            << " s = " << (elapsed_s > 0 ? static_cast<double>(c.delivered) / elapsed_s : 0.0)
            << " fps; dropped " << c.dropped << ", timed out " << c.timed_out << ", errors "
            << c.errored << ", reopened " << c.reopened << "\n"
            << "interval mean " << mean << " ms, jitter (std) " << std::sqrt(variance) << " ms\n";
  for (const std::string& note : camera.notes()) std::cout << "note: " << note << "\n";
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

void stream(drivers::Camera& camera, const CameraTestOptions& options) {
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
    if (status == drivers::NextStatus::lost && is_recording(options.config.device)) break;
    if (status != drivers::NextStatus::frame) continue;
    if (last != 0) intervals_ms.push_back(static_cast<double>(frame.timestamp_ns - last) / 1e6);
    last = frame.timestamp_ns;
    camera.release(frame);
  }
  camera.stop();
  print_report(camera, options.config.fps, intervals_ms,
               static_cast<double>(rt::monotonic_ns() - start) / 1e9);
}

void test_camera(CameraTestOptions options) {
  options.config.format = drivers::pixel_format_named(options.format);
  if (is_recording(options.config.device)) {
    drivers::FileCameraOptions file;
    file.loop = options.loop;
    file.faults = drivers::parse_faults(options.faults);
    drivers::FileCamera camera(file);
    return stream(camera, options);
  }
  if (!options.faults.empty())
    throw std::invalid_argument("--faults applies to file-backed cameras (a folder or container)");
  const std::unique_ptr<drivers::Camera> camera = drivers::open_camera(options.config);
  stream(*camera, options);
}

}  // namespace

void add_camera_commands(CLI::App& app) {
  auto profile_folder = std::make_shared<std::filesystem::path>();
  CLI::App* cameras = app.add_subcommand(
      "cameras", "List V4L2 capture devices with formats, sizes, rates and matching profiles");
  cameras
      ->add_option("--profiles", *profile_folder,
                   "Folder of camera profiles (default: PREFIX/share/rgbt-rig/cameras, else "
                   "config/cameras)")
      ->check(CLI::ExistingDirectory);
  // The default is looked for only when `cameras` runs, not at every command's start-up.
  cameras->callback([profile_folder] {
    list_cameras(profile_folder->empty() ? default_profile_folder() : *profile_folder);
  });
  auto options = std::make_shared<CameraTestOptions>();
  CLI::App* test =
      app.add_subcommand("camera-test", "Stream from one camera and report fps, drops and jitter");
  test->add_option("--device", options->config.device,
                   "/dev/videoN, \"fake\" for the in-memory device, or a recording (image "
                   "folder or raw container) served by a file-backed camera")
      ->required();
  test->add_option("--seconds", options->seconds, "How long to stream")->capture_default_str();
  test->add_option("--width", options->config.width, "Width asked for")
      ->capture_default_str()
      ->check(within(frame_side_px));
  test->add_option("--height", options->config.height, "Height asked for")
      ->capture_default_str()
      ->check(within(frame_side_px));
  test->add_option("--fps", options->config.fps, "Frame rate asked for")
      ->capture_default_str()
      ->check(within(camera_fps));
  test->add_option("--format", options->format, "YUYV, UYVY, MJPG, GREY, Y16, RGB3 or BGR3")
      ->capture_default_str();
  test->add_option("--faults", options->faults,
                   "File-backed faults, e.g. drop_every=10,stall_every=50,stall_ms=80,"
                   "corrupt_every=25,jitter_us=300,flat_field_every_s=3,flat_field_ms=500,seed=1");
  test->add_flag("--loop", options->loop, "Loop a recording instead of stopping at its end");
  test->callback([options] { test_camera(*options); });
}

}  // namespace rgbt::app
