// Opening the rig's cameras and turntable.
#include "rig/hardware_rig.h"

#include <iostream>

#include "drivers/camera/open_camera.h"
#include "drivers/gpio/fake_gpio.h"
#include "drivers/gpio/open_gpio.h"
#include "drivers/sim/turntable_plant.h"

namespace rgbt::rig {

namespace {

std::unique_ptr<drivers::GpioLines> lines_for(const RigSettings& config) {
  if (!config.gpio_fake) return drivers::open_gpio(config.gpio);
  return std::make_unique<drivers::FakeGpioLines>(rt::monotonic_clock());
}

}  // namespace

// Nothing else would say why some cycles track nothing: the loop finds no new frame on them.
std::string slow_camera_warning(const drivers::CameraConfig& asked,
                                const drivers::CameraConfig& granted, std::int64_t period_ns) {
  const double loop_hz = 1e9 / static_cast<double>(period_ns);
  if (granted.fps >= asked.fps || granted.fps >= loop_hz * 0.999) return "";
  return asked.device + ": the driver grants " + std::to_string(granted.fps) + " fps at " +
         std::to_string(granted.width) + "x" + std::to_string(granted.height) + ", not the " +
         std::to_string(asked.fps) + " asked: some of the loop's cycles find no new frame";
}

HardwareRig::HardwareRig(const RigSettings& config)
    : ccd_(drivers::open_camera(config.visible)),
      thermal_(drivers::open_camera(config.infrared)),
      gpio_(lines_for(config)),
      plant_(config.gpio_fake ? std::make_unique<drivers::sim::TurntablePlant>(
                                    static_cast<drivers::FakeGpioLines&>(*gpio_),
                                    drivers::sim::PlantConfig{
                                        config.turntable.steps_per_degree(), 7.0, -175.0, 175.0,
                                        config.turntable.home_angle_deg, 1'000, 200})
                              : nullptr),
      table_(config.turntable, *gpio_),
      hfov_deg_(config.hfov_deg) {
  ccd_->configure(config.visible);
  thermal_->configure(config.infrared);
  for (const drivers::CameraConfig* asked : {&config.visible, &config.infrared}) {
    const drivers::Camera& camera = asked == &config.visible ? *ccd_ : *thermal_;
    const std::string warning =
        slow_camera_warning(*asked, camera.granted(), config.loop.period_ns);
    if (!warning.empty()) std::cerr << "warning: " << warning << "\n";
  }
  table_.start_thread(rt::monotonic_clock(), config.step_rt);
}

HardwareRig::~HardwareRig() {
  table_.disable();
  table_.stop_thread();
}

void HardwareRig::home() { drivers::home_and_wait(table_, rt::monotonic_clock(), 60'000'000'000); }

}  // namespace rgbt::rig
