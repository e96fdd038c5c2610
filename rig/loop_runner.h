// Drives a RigLoop to its end the same way for `run`, `capture` and `replay`: RT set-up, the
// capture threads (real time) or cameras pumped in the loop (virtual clock), the watchdog, the
// status line, SIGINT/SIGTERM/SIGHUP, and the turntable disabled at the end.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <thread>

#include "rig/loop_report.h"
#include "rig/rig_loop.h"
#include "rig/session_recorder.h"
#include "rt/rt_setup.h"

namespace rgbt::rig {

struct LoopRun {
  bool virtual_clock = false;
  std::uint64_t cycles = 0;  // 0: until the recorded streams end
  rt::RtRequest rt;          // the loop thread
  rt::RtRequest capture_rt;  // each capture thread
  SessionRecorder* recorder = nullptr;
  // Without a recorder: who else records the tracked pairs (the console's recording switch).
  CycleSubscriber* recording = nullptr;
  std::function<void(const CycleRecord&)> on_record;  // off the RT thread (or after the cycle)
};

// Disables the turntable once the loop has not begun a cycle for `silent_periods` of its periods,
// on the real clock (a stalled loop, whatever its clock), and keeps systemd's watchdog fed while
// it beats.
class LoopWatchdog {
 public:
  static constexpr std::int64_t silent_periods = 10;
  LoopWatchdog(const RigLoop& loop, drivers::Turntable& table);
  ~LoopWatchdog();
  LoopWatchdog(const LoopWatchdog&) = delete;
  LoopWatchdog& operator=(const LoopWatchdog&) = delete;
  bool tripped() const { return tripped_.load(); }

 private:
  std::atomic<bool> done_{false};
  std::atomic<bool> tripped_{false};
  std::thread thread_;
};

// drive_loop's watchdog: one in real time; none on a virtual clock, where nothing is live to
// protect and a replay must not depend on real time.
std::unique_ptr<LoopWatchdog> watch_loop(const RigLoop& loop, drivers::Turntable& table,
                                         const LoopRun& run);

// Runs the loop; the capture threads and the turntable's state are left stopped and disabled.
LoopReport drive_loop(RigLoop& loop, CaptureThread& visible, CaptureThread& infrared,
                      drivers::Turntable& table, rt::Clock& clock, const LoopRun& run);

}  // namespace rgbt::rig
