// Which of config/cameras/'s profiles `rgbt-rig cameras` suggests for devices described as their
// drivers describe them.
#include "app/camera_profiles.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "app/rig_config.h"
#include "tests/unit/test_data.h"

namespace rgbt::app {

// The tests reach the rooms the application assembles.
using namespace rig;
using namespace op;
namespace {

const std::vector<CameraProfile>& shipped_profiles() {
  static const std::vector<CameraProfile> profiles =
      load_camera_profiles(std::filesystem::path(RGBT_SOURCE_DIR) / "config" / "cameras");
  return profiles;
}

std::vector<std::string> suggested(const drivers::DeviceDescription& device) {
  std::vector<std::string> names;
  for (const CameraProfile& profile : profiles_for(device, shipped_profiles()))
    names.push_back(profile.name + ":" + profile.role);
  return names;
}

using Names = std::vector<std::string>;

TEST(CameraProfiles, ALeptonBehindAPureThermalBoardGetsItsProfile) {
  drivers::DeviceDescription lepton{
      "/dev/video2", "PureThermal (fw:v1.3.0)", "uvcvideo", "usb-0000:00:14.0-2", {}};
  lepton.formats = {{"UYVY", "UYVY 4:2:2", {{160, 120, {9.0}}}},
                    {"Y16 ", "16-bit Greyscale", {{160, 120, {9.0}}}},
                    {"GREY", "8-bit Greyscale", {{160, 120, {9.0}}}}};
  EXPECT_EQ(suggested(lepton), Names{"lepton35-purethermal:infrared"});
}

TEST(CameraProfiles, ABoson640IsNotTakenForABoson320) {
  drivers::DeviceDescription boson{"/dev/video0", "Boson", "uvcvideo", "usb-1", {}};
  boson.formats = {{"Y16 ", "16-bit Greyscale", {{640, 512, {30.0, 60.0}}}}};
  EXPECT_EQ(suggested(boson), Names{"boson640:infrared"});
}

// A core that sends picture and counts in one 256 × 384 YUYV frame offers no Y16 mode: it gets
// the profile that reads its counts below the picture, and a core in its Y16 mode the other.
TEST(CameraProfiles, ACoreSendingCountsBelowItsPictureGetsTheProfileThatReadsThem) {
  drivers::DeviceDescription packed{"/dev/video2", "USB Camera", "uvcvideo", "usb-4", {}};
  packed.formats = {{"YUYV", "YUYV 4:2:2", {{256, 384, {25.0}}, {256, 192, {25.0}}}}};
  EXPECT_EQ(suggested(packed), Names{"usb-core-256x192-counts:infrared"});
  drivers::DeviceDescription plain{"/dev/video2", "USB Camera", "uvcvideo", "usb-4", {}};
  plain.formats = {{"Y16 ", "16-bit Greyscale", {{256, 192, {25.0}}}}};
  EXPECT_EQ(suggested(plain), Names{"usb-core-256x192:infrared"});
}

// Its fixed mapping is written in degrees: 0 and 40 °C are TLinear's 27315 and 31315 counts.
TEST(CameraProfiles, TheLeptonsMappingInDegreesIsReadAsItsTLinearCounts) {
  const RigConfig lepton = load_rig_config(std::filesystem::path(RGBT_SOURCE_DIR) / "config" /
                                           "cameras" / "lepton35-purethermal.yaml");
  EXPECT_EQ(lepton.thermal_mapping.mode, drivers::ThermalMapping::Mode::fixed);
  EXPECT_EQ(lepton.thermal_mapping.low, 27315);
  EXPECT_EQ(lepton.thermal_mapping.high, 31315);
}

TEST(CameraProfiles, AUvcCameraGetsEveryCcdProfileItCanRun) {
  drivers::DeviceDescription webcam{"/dev/video0", "HD Webcam", "uvcvideo", "usb-3", {}};
  webcam.formats = {{"YUYV", "YUYV 4:2:2", {{640, 480, {30.0, 15.0}}, {1280, 720, {10.0}}}},
                    {"MJPG", "Motion-JPEG", {{640, 480, {30.0}}, {1280, 720, {29.97}}}}};
  EXPECT_EQ(suggested(webcam), (Names{"uvc-ccd-1280x720:visible", "uvc-ccd-640x480:visible"}));
}

TEST(CameraProfiles, ADeviceThatOffersNoProfilesModeGetsNone) {
  drivers::DeviceDescription other{"/dev/video4", "vivid", "vivid", "platform:vivid-000", {}};
  other.formats = {{"YUYV", "YUYV 4:2:2", {{320, 180, {25.0}}}},
                   {"Y16 ", "16-bit Greyscale", {{160, 120, {25.0}}}}};
  EXPECT_TRUE(suggested(other).empty());
}

TEST(CameraProfiles, AMalformedProfileIsRefusedNamingItsFile) {
  const std::filesystem::path folder = test::scratch_folder();
  std::ofstream(folder / "broken.yaml") << "cameras:\n  infrared:\n    widht: 160\n";
  try {
    load_camera_profiles(folder);
    ADD_FAILURE() << "a profile with an unknown key was read";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("broken.yaml"), std::string::npos) << error.what();
  }
}

}  // namespace
}  // namespace rgbt::app
