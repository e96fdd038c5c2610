// The camera profiles of config/cameras/ and which of them a V4L2 device found on the machine
// can run, for `rgbt-rig cameras` to suggest.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "drivers/camera/camera.h"
#include "drivers/camera/open_camera.h"

namespace rgbt::app {

struct CameraProfile {
  std::string name;  // the file's stem: "lepton35-purethermal"
  std::string role;  // the block the profile sets: "visible" or "infrared"
  drivers::CameraConfig camera;
};

// Every *.yaml of `folder`, read as a rig configuration (a malformed one is an error naming its
// file and line), in name order.
std::vector<CameraProfile> load_camera_profiles(const std::filesystem::path& folder);

// The profiles whose format, size and rate `device` offers.
std::vector<CameraProfile> profiles_for(const drivers::DeviceDescription& device,
                                        const std::vector<CameraProfile>& profiles);

// Where the profiles are: installed beside the binary (PREFIX/share/rgbt-rig/cameras), else a
// checkout's config/cameras under the working folder; empty when neither exists.
std::filesystem::path default_profile_folder();

}  // namespace rgbt::app
