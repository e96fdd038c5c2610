// The operator's turntable controls on the rig's turntable driver.
#include "rig/rig_controls.h"

#include "drivers/turntable/turntable.h"
#include "rt/monotonic_clock.h"

namespace rgbt::rig {

TableStatus TurntableControl::status() const {
  TableStatus s;
  const drivers::TurntableState state = table_.state();
  s.reason = table_.stop_reason();
  s.held = state == drivers::TurntableState::fault;
  s.state = s.held && s.reason.rfind("e-stop", 0) == 0 ? "e-stop" : drivers::to_string(state);
  s.angle_deg = table_.angle_deg();
  s.rate_deg_s = table_.rate_deg_s();
  s.homed = table_.homed();
  s.soft_min_deg = table_.mechanics().soft_min_deg;
  s.soft_max_deg = table_.mechanics().soft_max_deg;
  return s;
}

// The step thread services the table every step period, well under a millisecond at speed and a
// few milliseconds at rest: the latch is looked for every half millisecond.
bool TurntableControl::estop() {
  table_.estop();
  const std::int64_t until = rt::monotonic_ns() + std::int64_t{latch_wait_ms} * 1'000'000;
  while (!table_.estop_latched()) {
    if (rt::monotonic_ns() > until) return false;
    rt::sleep_until_ns(rt::monotonic_ns() + 500'000);
  }
  return true;
}

void TurntableControl::clear_estop() { table_.reset_fault(); }

}  // namespace rgbt::rig
