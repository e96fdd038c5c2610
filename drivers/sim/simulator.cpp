// Advancing simulated time through the turntable's step events.
#include "drivers/sim/simulator.h"

#include <algorithm>

namespace rgbt::drivers::sim {

Simulator::Simulator(rt::Clock& clock, const SceneConfig& scene, const PlantConfig& plant)
    : clock_(clock),
      virtual_time_(dynamic_cast<rt::VirtualClock*>(&clock) != nullptr),
      start_ns_(clock.now_ns()),
      scene_(scene),
      gpio_(clock),
      plant_(gpio_, plant) {}

void Simulator::advance_to(std::int64_t t_ns) {
  if (!virtual_time_ || table_ == nullptr) return clock_.sleep_until_ns(t_ns);
  while (clock_.now_ns() < t_ns)
    clock_.sleep_until_ns(std::min(table_->service(clock_.now_ns()), t_ns));
}

}  // namespace rgbt::drivers::sim
