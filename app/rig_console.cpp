// The console joined to the loop: its view subscribed to the loop's cycles, its ring as the loop's
// commands, and its registry of figures for the status beside each record.
#include "app/rig_console.h"

namespace rgbt::app {

std::function<void(const rig::CycleRecord&)> attach_console(op::Console& console,
                                                            rig::RigLoop& loop) {
  loop.topic().subscribe(console.view());
  loop.take_commands(&console.commands());
  console.figures_from(&loop.figures());
  return [&console](const rig::CycleRecord& record) { console.observe(record); };
}

}  // namespace rgbt::app
