// A thermal core that sends its 16-bit counts below a picture in one YUYV frame twice the band's
// height (many 256 × 192 USB cores give 256 × 384): the lower half, as the Y16 frames of a camera
// of the band's size, so registration, mapping and recording read it as any Y16 camera.
#pragma once

#include <memory>

#include "drivers/camera/camera.h"

namespace rgbt::drivers {

// What the device is asked for to give the band `band`: the band itself when plain, else YUYV
// frames of its width and twice its height.
CameraConfig device_frames(const CameraConfig& band);

class CountsBelowPictureCamera final : public Camera {
 public:
  explicit CountsBelowPictureCamera(Camera& device) : device_(device) {}
  // Owning the device it cuts the counts from (open_camera's).
  explicit CountsBelowPictureCamera(std::unique_ptr<Camera> device)
      : owned_(std::move(device)), device_(*owned_) {}

  // `config` is the band's: width × height of Y16 counts. The device is asked for YUYV frames of
  // width × 2·height; std::runtime_error, naming the device, for a format other than Y16 or a
  // granted frame whose height does not halve.
  void configure(const CameraConfig& config) override;
  const CameraConfig& granted() const override { return granted_; }
  void start() override { device_.start(); }
  // The device's frame from its lower half on: its counts, little-endian as YUYV's bytes lie.
  NextStatus next(std::int64_t deadline_ns, CameraFrame& frame) override;
  void release(const CameraFrame& frame) override;
  void stop() override { device_.stop(); }
  const CameraCounters& counters() const override { return device_.counters(); }
  std::string identity() const override { return device_.identity(); }
  std::vector<std::string> notes() const override { return device_.notes(); }

 private:
  std::uint32_t picture_bytes(const CameraFrame& counts) const;

  std::unique_ptr<Camera> owned_;  // null when the caller owns the device
  Camera& device_;
  CameraConfig granted_;
};

}  // namespace rgbt::drivers
