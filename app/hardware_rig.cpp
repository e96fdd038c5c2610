// Opening the rig's cameras and turntable.
#include "app/hardware_rig.h"

#include <stdexcept>

namespace rgbt::app {

HardwareRig::HardwareRig(const RigConfig& config)
    : ccd_(io_), thermal_(io_), gpio_(config.gpio), table_(config.turntable, gpio_) {
  ccd_.configure(config.visible);
  thermal_.configure(config.infrared);
  table_.start_thread(rt::monotonic_clock(), config.step_rt);
}

HardwareRig::~HardwareRig() {
  table_.disable();
  table_.stop_thread();
}

void HardwareRig::home() {
  table_.enable();
  table_.home();
  const std::int64_t give_up = rt::monotonic_ns() + 60'000'000'000;
  while (!table_.homed() && rt::monotonic_ns() < give_up) {
    if (table_.state() == drivers::TurntableState::fault)
      throw std::runtime_error("turntable: " + table_.stop_reason() + " while homing");
    rt::sleep_until_ns(rt::monotonic_ns() + 10'000'000);
  }
  if (!table_.homed()) throw std::runtime_error("turntable: homing did not finish in 60 s");
}

}  // namespace rgbt::app
