// The simulator beneath the simulated rig (rig/simulated_rig.h) and a replay: the scene, the
// stepper plant behind the fake GPIO, and the passage of time. On a virtual clock it runs the
// turntable's step events itself as time advances, so a closed-loop run is deterministic; on the
// real clock the turntable steps on its own thread.
#pragma once

#include <algorithm>
#include <atomic>
#include <memory>

#include "drivers/gpio/fake_gpio.h"
#include "drivers/sim/scene.h"
#include "drivers/sim/turntable_plant.h"
#include "drivers/turntable/turntable.h"

namespace rgbt::drivers::sim {

// The simulator is also the clock the loop should run on: sleeping on it advances simulated time
// through the turntable's step events, so nothing skips past them.
class Simulator final : public rt::Clock {
 public:
  Simulator(rt::Clock& clock, const SceneConfig& scene, const PlantConfig& plant);

  std::int64_t now_ns() const override { return clock_.now_ns(); }
  void sleep_until_ns(std::int64_t at_ns) override { advance_to(at_ns); }

  FakeGpioLines& gpio() { return gpio_; }
  const Scene& scene() const { return scene_; }
  // While shown, both cameras see the collimator's field and target instead of the scene.
  void show_collimator(bool shown) { collimator_shown_.store(shown, std::memory_order_release); }
  bool collimator_shown() const { return collimator_shown_.load(std::memory_order_acquire); }
  const TurntablePlant& plant() const { return plant_; }
  rt::Clock& clock() { return clock_; }
  bool virtual_time() const { return virtual_time_; }
  // The turntable driving the plant. On a virtual clock the rig runs its step events; on the
  // real clock its own thread does, and the rig only reads its record of steps.
  void attach(Turntable* table) { table_ = table; }

  // Moves time to `t_ns`: on a virtual clock, servicing the turntable at each of its events.
  void advance_to(std::int64_t t_ns);
  double seconds_at(std::int64_t t_ns) const { return static_cast<double>(t_ns - start_ns_) / 1e9; }
  double table_angle_deg() const { return plant_.angle_deg(); }
  // Where the cameras pointed at `t_ns`. On the real clock a frame can be rendered after its
  // exposure time (its thread waited for a CPU) while the table has turned on: the plant's angle
  // now, less the turntable's travel since. On a virtual clock time stands at the exposure.
  double table_angle_at(std::int64_t t_ns) const {
    if (virtual_time_ || table_ == nullptr) return plant_.angle_deg();
    return plant_.angle_deg() - (table_->angle_deg() - table_->angle_at(t_ns));
  }
  // The table's turn from `from_ns` to `to_ns`, from its record of its steps (for motion blur).
  // Homing re-zeroes that record; the table cannot have turned faster than its top rate.
  double table_travel_deg(std::int64_t from_ns, std::int64_t to_ns) const {
    if (table_ == nullptr) return 0.0;
    const double most =
        table_->mechanics().max_rate_deg_s * static_cast<double>(to_ns - from_ns) / 1e9;
    return std::clamp(table_->angle_at(to_ns) - table_->angle_at(from_ns), -most, most);
  }

 private:
  rt::Clock& clock_;
  const bool virtual_time_;
  const std::int64_t start_ns_;
  Scene scene_;
  FakeGpioLines gpio_;
  TurntablePlant plant_;
  Turntable* table_ = nullptr;
  std::atomic<bool> collimator_shown_{false};
};

}  // namespace rgbt::drivers::sim
