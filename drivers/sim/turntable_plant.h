// The simulated turntable: a stepper that moves with the STEP pulses the fake GPIO emits while
// ENABLE is on, with limit and home switches at configured angles, and a check of the pulse
// timing a real driver chip needs.
#pragma once

#include <atomic>

#include "drivers/gpio/fake_gpio.h"

namespace rgbt::drivers::sim {

struct PlantConfig {
  double steps_per_degree = 0.0;
  double start_angle_deg = 0.0;  // where the table happens to be at power-on
  double limit_ccw_deg = -175.0;
  double limit_cw_deg = 175.0;
  double home_deg = 0.0;  // the home switch is closed at and below this angle
  std::int64_t min_pulse_ns = 1'000;
  std::int64_t min_dir_setup_ns = 200;
};

class TurntablePlant final : public GpioEdgeListener {
 public:
  // Listens to `gpio` and drives its switch inputs from the table's angle.
  TurntablePlant(FakeGpioLines& gpio, const PlantConfig& config);
  ~TurntablePlant() override;

  void on_edge(const GpioEdge& edge) override;
  double angle_deg() const { return static_cast<double>(steps()) / config_.steps_per_degree; }
  std::int64_t steps() const { return steps_.load(std::memory_order_acquire); }
  // Pulses a driver chip would miss or misread: too short, or DIR changed too late before them.
  std::uint64_t short_pulses() const { return short_pulses_; }
  std::uint64_t dir_setup_violations() const { return dir_setup_violations_; }
  std::uint64_t steps_while_disabled() const { return steps_while_disabled_; }

 private:
  void update_switches();

  FakeGpioLines& gpio_;
  PlantConfig config_;
  std::atomic<std::int64_t> steps_{0};  // stepped by the step thread, read by the cameras
  bool dir_cw_ = false;
  bool enabled_ = false;
  std::int64_t dir_changed_ns_ = 0;
  std::int64_t step_rose_ns_ = 0;
  std::uint64_t short_pulses_ = 0;
  std::uint64_t dir_setup_violations_ = 0;
  std::uint64_t steps_while_disabled_ = 0;
};

}  // namespace rgbt::drivers::sim
