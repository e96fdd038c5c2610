// Real-time set-up of the calling thread, each part optional and each refusal a warning rather
// than a failure: SCHED_FIFO priority, locked memory, a prefaulted stack, a CPU to run on, or a
// niceness for a thread that must give way to the loop.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace rgbt::rt {

struct RtRequest {
  int fifo_priority = 0;  // 1–99; 0 leaves the scheduler alone
  bool lock_memory = false;
  std::size_t prefault_stack_bytes = 0;
  int cpu = -1;  // -1 leaves the affinity alone
  int nice = 0;  // 1–19: the thread gives way to the others on a busy CPU; 0 leaves it alone
};

// Applies what it can to the calling thread; returns one warning per part that was refused,
// saying what to change (a capability, a systemd limit).
std::vector<std::string> apply_rt(const RtRequest& request);

}  // namespace rgbt::rt
