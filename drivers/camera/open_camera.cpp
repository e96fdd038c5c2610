// The camera chosen by its device's name, and the machine's capture devices.
#include "drivers/camera/open_camera.h"

#include "drivers/camera/counts_camera.h"
#include "drivers/camera/fake_v4l2_io.h"
#include "drivers/camera/v4l2_camera.h"
#include "drivers/camera/v4l2_devices.h"

namespace rgbt::drivers {

std::unique_ptr<Camera> open_camera(const CameraConfig& config) {
  auto device = std::make_unique<V4l2Camera>(v4l2_io_for(config.device));
  if (config.packing != FramePacking::counts_below_picture) return device;
  return std::make_unique<CountsBelowPictureCamera>(std::move(device));
}

std::vector<DeviceDescription> list_capture_devices(const std::vector<std::string>& paths) {
  LinuxV4l2Io io;
  return describe_devices(io, paths);
}

}  // namespace rgbt::drivers
