// The rig's hardware (`rig: hardware`): the CCD and thermal cameras through V4L2 and the
// turntable on libgpiod lines, stepping on its own thread, opened from the configuration. For a
// dry run of the same code, a camera's device may be "fake" (the in-memory V4L2 device, paced
// like a sensor) and `gpio.backend: fake` puts the simulated stepper behind fake lines.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "drivers/camera/counts_camera.h"
#include "drivers/camera/v4l2_camera.h"
#include "drivers/gpio/fake_gpio.h"
#include "drivers/gpio/libgpiod_lines.h"
#include "drivers/sim/turntable_plant.h"
#include "rig/rig_settings.h"

namespace rgbt::rig {

// The warning for a camera whose driver granted fewer frames a second than the loop runs cycles
// (a driver grants only rates it lists: vivid 25 fps at 640x480 when 30 are asked); empty when
// the camera keeps up.
std::string slow_camera_warning(const drivers::CameraConfig& asked,
                                const drivers::CameraConfig& granted, std::int64_t period_ns);

class HardwareRig {
 public:
  // Opens and negotiates both cameras and requests the GPIO lines; every failure names the
  // device or line, and a camera slower than the loop is warned of. The turntable starts
  // disabled.
  explicit HardwareRig(const RigSettings& config);
  ~HardwareRig();
  // Homes the table; throws std::runtime_error if it has not homed within 60 s.
  void home();

  drivers::V4l2Camera& ccd() { return ccd_; }
  // The thermal device, or its counts when they come below a picture (cameras.infrared.packing).
  drivers::Camera& thermal() {
    return counts_ ? static_cast<drivers::Camera&>(*counts_) : thermal_;
  }
  drivers::Turntable& table() { return table_; }

 private:
  std::unique_ptr<drivers::V4l2Io> ccd_io_;
  std::unique_ptr<drivers::V4l2Io> thermal_io_;
  drivers::V4l2Camera ccd_;
  drivers::V4l2Camera thermal_;
  std::optional<drivers::CountsBelowPictureCamera> counts_;
  std::unique_ptr<drivers::GpioLines> gpio_;
  std::unique_ptr<drivers::sim::TurntablePlant> plant_;  // behind fake lines only
  drivers::Turntable table_;
};

}  // namespace rgbt::rig
