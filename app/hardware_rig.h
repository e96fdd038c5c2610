// The rig's hardware (`rig: hardware`): the CCD and thermal cameras through V4L2 and the
// turntable on libgpiod lines, stepping on its own thread, opened from the configuration.
#pragma once

#include "app/rig_config.h"
#include "drivers/camera/v4l2_camera.h"
#include "drivers/gpio/libgpiod_lines.h"

namespace rgbt::app {

class HardwareRig {
 public:
  // Opens and negotiates both cameras and requests the GPIO lines; every failure names the
  // device or line. The turntable starts disabled.
  explicit HardwareRig(const RigConfig& config);
  ~HardwareRig();
  // Homes the table; throws std::runtime_error if it has not homed within 60 s.
  void home();

  drivers::V4l2Camera& ccd() { return ccd_; }
  drivers::V4l2Camera& thermal() { return thermal_; }
  drivers::Turntable& table() { return table_; }

 private:
  drivers::LinuxV4l2Io io_;
  drivers::V4l2Camera ccd_;
  drivers::V4l2Camera thermal_;
  drivers::LibgpiodLines gpio_;
  drivers::Turntable table_;
};

}  // namespace rgbt::app
