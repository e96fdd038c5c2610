// The console joined to the loop: its view as the loop's view tap, its ring as the loop's
// commands, and the loop's counters beside each record for its status.
#include "app/rig_console.h"

namespace rgbt::app {

std::function<void(const rig::CycleRecord&)> attach_console(op::Console& console,
                                                            rig::RigLoop& loop) {
  loop.view(&console.view());
  loop.take_commands(&console.commands());
  return [&console, &loop](const rig::CycleRecord& record) {
    console.observe(record, {loop.timing().misses(), loop.camera_drops() + loop.records_dropped(),
                             loop.unpaired()});
  };
}

}  // namespace rgbt::app
