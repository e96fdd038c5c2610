// VIDIOC_QUERYCAP, ENUM_FMT, ENUM_FRAMESIZES and ENUM_FRAMEINTERVALS over the devices found.
#include "drivers/camera/v4l2_devices.h"

#include <fcntl.h>
#include <linux/videodev2.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>

#include "drivers/camera/pixel_format.h"

namespace rgbt::drivers {
namespace {

std::string text(const std::uint8_t* bytes, std::size_t size) {
  const auto* begin = reinterpret_cast<const char*>(bytes);
  return std::string(begin, strnlen(begin, size));
}

std::vector<double> rates(V4l2Io& io, int fd, std::uint32_t fourcc, std::uint32_t width,
                          std::uint32_t height) {
  std::vector<double> fps;
  v4l2_frmivalenum interval{};
  interval.pixel_format = fourcc;
  interval.width = width;
  interval.height = height;
  while (ioctl_retrying(io, fd, VIDIOC_ENUM_FRAMEINTERVALS, &interval) == 0 &&
         interval.type == V4L2_FRMIVAL_TYPE_DISCRETE) {
    if (interval.discrete.numerator > 0) {
      fps.push_back(static_cast<double>(interval.discrete.denominator) /
                    interval.discrete.numerator);
    }
    ++interval.index;
  }
  return fps;
}

std::vector<FrameSizeRates> sizes(V4l2Io& io, int fd, std::uint32_t fourcc) {
  std::vector<FrameSizeRates> all;
  v4l2_frmsizeenum size{};
  size.pixel_format = fourcc;
  while (ioctl_retrying(io, fd, VIDIOC_ENUM_FRAMESIZES, &size) == 0) {
    if (size.type == V4L2_FRMSIZE_TYPE_DISCRETE) {
      all.push_back({static_cast<int>(size.discrete.width), static_cast<int>(size.discrete.height),
                     rates(io, fd, fourcc, size.discrete.width, size.discrete.height)});
      ++size.index;
      continue;
    }
    all.push_back({static_cast<int>(size.stepwise.min_width),
                   static_cast<int>(size.stepwise.min_height),
                   {}});
    all.push_back({static_cast<int>(size.stepwise.max_width),
                   static_cast<int>(size.stepwise.max_height),
                   {}});
    break;
  }
  return all;
}

}  // namespace

std::vector<DeviceDescription> describe_devices(V4l2Io& io, const std::vector<std::string>& paths) {
  std::vector<DeviceDescription> devices;
  for (const std::string& path : paths) {
    const int fd = io.open(path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) continue;
    v4l2_capability capability{};
    const bool capture =
        ioctl_retrying(io, fd, VIDIOC_QUERYCAP, &capability) == 0 &&
        (((capability.capabilities & V4L2_CAP_DEVICE_CAPS) ? capability.device_caps
                                                           : capability.capabilities) &
         V4L2_CAP_VIDEO_CAPTURE);
    if (capture) {
      DeviceDescription device{path,
                               text(capability.card, sizeof capability.card),
                               text(capability.driver, sizeof capability.driver),
                               text(capability.bus_info, sizeof capability.bus_info),
                               {}};
      v4l2_fmtdesc format{};
      format.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      while (ioctl_retrying(io, fd, VIDIOC_ENUM_FMT, &format) == 0) {
        device.formats.push_back({fourcc_text(format.pixelformat),
                                  text(format.description, sizeof format.description),
                                  sizes(io, fd, format.pixelformat)});
        ++format.index;
      }
      devices.push_back(std::move(device));
    }
    io.close(fd);
  }
  return devices;
}

std::vector<std::string> video_device_paths() {
  std::vector<std::string> paths;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator("/dev", error)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("video", 0) == 0) paths.push_back(entry.path().string());
  }
  std::sort(paths.begin(), paths.end());
  return paths;
}

}  // namespace rgbt::drivers
