// The cameras' front door: a camera opened from its configuration and the capture devices on this
// machine listed, with the backends (V4L2 through its seam, the in-memory fake device) behind
// it, so what assembles a rig names no backend.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "drivers/camera/camera.h"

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

// A camera for `config.device`, not yet configured: a V4L2 device node (/dev/videoN), or "fake",
// the in-memory V4L2 device paced like a sensor; its counts cut from below the picture when
// `config.packing` says so. Throws std::runtime_error naming the device when it cannot be opened.
std::unique_ptr<Camera> open_camera(const CameraConfig& config);

// /dev/video* on this machine, sorted.
std::vector<std::string> video_device_paths();

// The V4L2 capture devices among `paths` (others, and those that cannot be opened, are left
// out), with their formats, sizes and rates.
std::vector<DeviceDescription> list_capture_devices(const std::vector<std::string>& paths);

}  // namespace rgbt::drivers
