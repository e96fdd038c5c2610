// Enumerates V4L2 capture devices with their formats, frame sizes and frame rates.
#pragma once

#include <string>
#include <vector>

#include "drivers/camera/v4l2_io.h"

namespace rgbt::drivers {

struct FrameSizeRates {
  int width = 0;
  int height = 0;
  std::vector<double> fps;  // discrete rates; empty when the driver reports a range
};

struct FormatDescription {
  std::string fourcc;
  std::string description;
  std::vector<FrameSizeRates> sizes;  // discrete sizes; a stepwise range gives its two ends
};

struct DeviceDescription {
  std::string path;
  std::string card;
  std::string driver;
  std::string bus;
  std::vector<FormatDescription> formats;
};

// The capture devices among `paths` (others, and those that cannot be opened, are left out).
std::vector<DeviceDescription> describe_devices(V4l2Io& io, const std::vector<std::string>& paths);

// /dev/video* on this machine, sorted.
std::vector<std::string> video_device_paths();

}  // namespace rgbt::drivers
