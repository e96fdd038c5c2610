// The operator's console on a running loop: the assembly that joins the two rooms, so that the
// console knows the loop only through its topic and command ring.
#pragma once

#include <functional>

#include "operator/console/console.h"
#include "rig/rig_loop.h"

namespace rgbt::app {

// Connects `console` to `loop`, its view, its commands and its figures; the observer returned,
// called with each cycle's record on the drain thread (LoopRun::on_record), keeps the status.
std::function<void(const rig::CycleRecord&)> attach_console(op::Console& console,
                                                            rig::RigLoop& loop);

}  // namespace rgbt::app
