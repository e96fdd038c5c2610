// Reading the camera profiles and matching them against what a device offers.
#include "app/camera_profiles.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "app/rig_config.h"
#include "drivers/camera/counts_camera.h"
#include "drivers/camera/pixel_format.h"

namespace rgbt::app {
namespace {

// A driver's discrete rates are fractions (8.7 Hz reads as 9/1 on a PureThermal, 30000/1001 on
// many UVC cameras): a profile's whole-number rate matches the nearest.
constexpr double rate_tolerance = 0.5;

bool offers(const drivers::DeviceDescription& device, const drivers::CameraConfig& band) {
  const drivers::CameraConfig camera = drivers::device_frames(band);
  const std::string fourcc = drivers::to_string(camera.format);
  for (const drivers::FormatDescription& format : device.formats) {
    if (format.fourcc != fourcc) continue;
    for (const drivers::FrameSizeRates& size : format.sizes) {
      if (size.width != camera.width || size.height != camera.height) continue;
      if (size.fps.empty()) return true;  // a range of rates: the driver sets what is asked
      if (std::any_of(size.fps.begin(), size.fps.end(),
                      [&](double fps) { return std::abs(fps - camera.fps) <= rate_tolerance; }))
        return true;
    }
  }
  return false;
}

}  // namespace

std::vector<CameraProfile> load_camera_profiles(const std::filesystem::path& folder) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml")
      files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  std::vector<CameraProfile> profiles;
  for (const std::filesystem::path& file : files) {
    const RigConfig config = load_rig_config(file);
    // The configuration fills the block a profile leaves out with defaults: which one the file
    // itself sets is read from its text.
    const YAML::Node cameras = YAML::Load(config.text)["cameras"];
    for (const char* role : {"visible", "infrared"}) {
      if (!cameras[role]) continue;
      profiles.push_back({file.stem().string(), role,
                          std::string(role) == "visible" ? config.visible : config.infrared});
    }
  }
  return profiles;
}

std::vector<CameraProfile> profiles_for(const drivers::DeviceDescription& device,
                                        const std::vector<CameraProfile>& profiles) {
  std::vector<CameraProfile> matching;
  std::copy_if(profiles.begin(), profiles.end(), std::back_inserter(matching),
               [&](const CameraProfile& profile) { return offers(device, profile.camera); });
  return matching;
}

std::filesystem::path default_profile_folder() {
  std::error_code error;
  const std::filesystem::path binary = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const std::filesystem::path installed =
        binary.parent_path().parent_path() / "share" / "rgbt-rig" / "cameras";
    if (std::filesystem::is_directory(installed, error)) return installed;
  }
  const std::filesystem::path checkout = std::filesystem::path("config") / "cameras";
  return std::filesystem::is_directory(checkout, error) ? checkout : std::filesystem::path();
}

}  // namespace rgbt::app
