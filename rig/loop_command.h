// What the operator asks of the running loop (retarget, stop tracking, jog, stop, home), carried
// from the console's threads to the loop through a bounded lock-free ring read at the start of a
// cycle, so a command never makes the loop wait.
#pragma once

#include <cstdint>
#include <mutex>

#include "rt/spsc_ring.h"
#include "tracker/box.h"

namespace rgbt::rig {

enum class LoopCommandKind : std::uint8_t { target, stop_tracking, jog, stop_table, home };

// A jog holds this long after its command, on the real clock: the console's page repeats it
// every 100 ms while its button is held, and `ctl jog` for its duration, so a released button, a
// closed page, a hidden tab or a dropped connection all stop the table within it.
constexpr std::int64_t jog_hold_ns = 300'000'000;

struct LoopCommand {
  LoopCommandKind kind = LoopCommandKind::stop_tracking;
  Box box;                // target: where to start tracking, 1-based, on the CCD's grid
  double rate_deg_s = 0;  // jog: signed, clockwise positive
};

// Many console threads may send; only the loop receives. The senders share one lock among
// themselves, which the loop never takes: its side is the ring's lock-free pop.
class LoopCommandQueue {
 public:
  // False when the loop has not taken the commands before (16 pending): the caller says busy.
  bool send(const LoopCommand& command) {
    const std::lock_guard<std::mutex> one_sender(senders_);
    return ring_.push(command);
  }
  // Loop side.
  bool receive(LoopCommand& command) { return ring_.pop(command); }

 private:
  std::mutex senders_;
  rt::SpscRing<LoopCommand, 16> ring_;
};

}  // namespace rgbt::rig
