// The console joined to the loop: its view as the loop's view tap, its ring as the loop's
// commands, and its registry of figures for the status beside each record.
#include "app/rig_console.h"

namespace rgbt::app {

std::function<void(const rig::CycleRecord&)> attach_console(op::Console& console,
                                                            rig::RigLoop& loop) {
  loop.view(&console.view());
  loop.take_commands(&console.commands());
  console.figures_from(&loop.figures());
  return [&console](const rig::CycleRecord& record) { console.observe(record); };
}

}  // namespace rgbt::app
