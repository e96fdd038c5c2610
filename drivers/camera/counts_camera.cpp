// The counts below a thermal core's picture, as a Y16 camera of the band's size.
#include "drivers/camera/counts_camera.h"

#include <stdexcept>

namespace rgbt::drivers {

CameraConfig device_frames(const CameraConfig& band) {
  if (band.packing == FramePacking::plain) return band;
  CameraConfig whole = band;
  whole.format = PixelFormat::yuyv;
  whole.height = 2 * band.height;
  whole.packing = FramePacking::plain;
  return whole;
}

void CountsBelowPictureCamera::configure(const CameraConfig& config) {
  if (config.format != PixelFormat::y16)
    throw std::runtime_error(config.device +
                             ": counts below a picture are 16-bit (format Y16), not " +
                             to_string(config.format));
  CameraConfig band = config;
  band.packing = FramePacking::counts_below_picture;
  device_.configure(device_frames(band));
  const CameraConfig& got = device_.granted();
  if (got.height % 2 != 0)
    throw std::runtime_error(config.device + ": the driver grants YUYV frames " +
                             std::to_string(got.width) + "x" + std::to_string(got.height) +
                             ", whose height does not halve into a picture and its counts");
  granted_ = got;
  granted_.format = PixelFormat::y16;
  granted_.height = got.height / 2;
  granted_.packing = FramePacking::counts_below_picture;
}

std::uint32_t CountsBelowPictureCamera::picture_bytes(const CameraFrame& counts) const {
  return counts.stride * static_cast<std::uint32_t>(granted_.height);
}

NextStatus CountsBelowPictureCamera::next(std::int64_t deadline_ns, CameraFrame& frame) {
  const NextStatus status = device_.next(deadline_ns, frame);
  if (status != NextStatus::frame) return status;
  const std::uint32_t picture = picture_bytes(frame);
  frame.data += picture;
  frame.bytes = frame.bytes > picture ? frame.bytes - picture : 0;
  frame.height = granted_.height;
  frame.format = PixelFormat::y16;
  return status;
}

// The device gets back the frame it gave.
void CountsBelowPictureCamera::release(const CameraFrame& frame) {
  CameraFrame whole = frame;
  const std::uint32_t picture = picture_bytes(frame);
  whole.data -= picture;
  whole.bytes += picture;
  whole.height = 2 * granted_.height;
  whole.format = PixelFormat::yuyv;
  device_.release(whole);
}

}  // namespace rgbt::drivers
