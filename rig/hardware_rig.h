// The rig's hardware (`rig: hardware`): the CCD and thermal cameras through V4L2 and the
// turntable on libgpiod lines, stepping on its own thread, opened from the configuration. For a
// dry run of the same code, a camera's device may be "fake" (the in-memory V4L2 device, paced
// like a sensor) and `gpio.backend: fake` puts the simulated stepper behind fake lines.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "drivers/camera/camera.h"
#include "drivers/gpio/gpio_lines.h"
#include "drivers/turntable/turntable.h"
#include "rig/rig.h"
#include "rig/rig_settings.h"

namespace rgbt::drivers::sim {
class TurntablePlant;
}  // namespace rgbt::drivers::sim

namespace rgbt::rig {

// The warning for a camera whose driver granted fewer frames a second than the loop runs cycles
// (a driver grants only rates it lists: vivid 25 fps at 640x480 when 30 are asked); empty when
// the camera keeps up.
std::string slow_camera_warning(const drivers::CameraConfig& asked,
                                const drivers::CameraConfig& granted, std::int64_t period_ns);

class HardwareRig final : public Rig {
 public:
  // Opens and negotiates both cameras and requests the GPIO lines; every failure names the
  // device or line, and a camera slower than the loop is warned of. The turntable starts
  // disabled.
  explicit HardwareRig(const RigSettings& config);
  ~HardwareRig() override;

  rt::Clock& clock() override { return rt::monotonic_clock(); }
  drivers::Camera& ccd() override { return *ccd_; }
  // The thermal device, or its counts when they come below a picture (cameras.infrared.packing).
  drivers::Camera& thermal() override { return *thermal_; }
  drivers::Turntable& table() override { return table_; }
  // A pinhole lens of the configured field of view over the width the CCD granted.
  double focal_px() override { return drivers::focal_length_px(ccd_->granted().width, hfov_deg_); }
  // Within 60 s.
  void home() override;

 private:
  std::unique_ptr<drivers::Camera> ccd_;
  std::unique_ptr<drivers::Camera> thermal_;
  std::unique_ptr<drivers::GpioLines> gpio_;
  std::unique_ptr<drivers::sim::TurntablePlant> plant_;  // behind fake lines only
  drivers::Turntable table_;
  double hfov_deg_;
};

}  // namespace rgbt::rig
