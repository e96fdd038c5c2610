// The simulated stepper and its switches.
#include "drivers/sim/turntable_plant.h"

#include <cmath>

namespace rgbt::drivers::sim {

TurntablePlant::TurntablePlant(FakeGpioLines& gpio, const PlantConfig& config)
    : gpio_(gpio),
      config_(config),
      steps_(std::lround(config.start_angle_deg * config.steps_per_degree)),
      dir_cw_(gpio.level(GpioLine::dir)),
      enabled_(gpio.level(GpioLine::enable)) {
  gpio_.listen(this);
  update_switches();
}

TurntablePlant::~TurntablePlant() { gpio_.listen(nullptr); }

void TurntablePlant::on_edge(const GpioEdge& edge) {
  switch (edge.line) {
    case GpioLine::dir:
      dir_cw_ = edge.asserted;
      dir_changed_ns_ = edge.t_ns;
      return;
    case GpioLine::enable:
      enabled_ = edge.asserted;
      return;
    case GpioLine::step:
      if (!edge.asserted) {
        if (edge.t_ns - step_rose_ns_ < config_.min_pulse_ns) ++short_pulses_;
        return;
      }
      step_rose_ns_ = edge.t_ns;
      if (!enabled_) {
        ++steps_while_disabled_;
        return;
      }
      if (edge.t_ns - dir_changed_ns_ < config_.min_dir_setup_ns) ++dir_setup_violations_;
      steps_.fetch_add(dir_cw_ ? 1 : -1, std::memory_order_acq_rel);
      update_switches();
      return;
    default:
      return;
  }
}

void TurntablePlant::update_switches() {
  const double angle = angle_deg();
  gpio_.drive_input(GpioLine::limit_ccw, angle <= config_.limit_ccw_deg);
  gpio_.drive_input(GpioLine::limit_cw, angle >= config_.limit_cw_deg);
  gpio_.drive_input(GpioLine::home, angle <= config_.home_deg);
}

}  // namespace rgbt::drivers::sim
