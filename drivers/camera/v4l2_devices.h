// Enumerates V4L2 capture devices with their formats, frame sizes and frame rates, through the
// V4L2 seam (the backend behind list_capture_devices).
#pragma once

#include <string>
#include <vector>

#include "drivers/camera/open_camera.h"
#include "drivers/camera/v4l2_io.h"

namespace rgbt::drivers {

// The capture devices among `paths` (others, and those that cannot be opened, are left out).
std::vector<DeviceDescription> describe_devices(V4l2Io& io, const std::vector<std::string>& paths);

}  // namespace rgbt::drivers
