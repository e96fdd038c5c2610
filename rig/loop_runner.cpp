// The loop's driver shared by run, capture and replay.
#include "rig/loop_runner.h"

#include <atomic>
#include <csignal>
#include <iostream>
#include <memory>
#include <thread>

#include "rt/systemd_notify.h"

namespace rgbt::rig {
namespace {

std::atomic<bool> stop_signal{false};
extern "C" void on_stop_signal(int) { stop_signal.store(true); }

}  // namespace

LoopWatchdog::LoopWatchdog(const RigLoop& loop, drivers::Turntable& table)
    : thread_([this, &loop, &table, period_ns = loop.timing().period_ns()] {
        rt::SystemdNotifier systemd;
        systemd.ready();
        while (!done_.load()) {
          const std::int64_t now = rt::monotonic_ns();
          const bool beating =
              loop.heartbeat_ns() == 0 || now - loop.heartbeat_ns() < silent_periods * period_ns;
          if (!beating && !tripped_.exchange(true)) {
            table.disable();
            std::cerr << "watchdog: the loop stopped beating; turntable disabled\n";
          }
          if (beating) systemd.keep_alive(now);
          rt::sleep_until_ns(now + period_ns);
        }
        systemd.stopping();
      }) {}

LoopWatchdog::~LoopWatchdog() {
  done_.store(true);
  thread_.join();
}

std::unique_ptr<LoopWatchdog> watch_loop(const RigLoop& loop, drivers::Turntable& table,
                                         const LoopRun& run) {
  if (run.virtual_clock) return nullptr;
  return std::make_unique<LoopWatchdog>(loop, table);
}

LoopReport drive_loop(RigLoop& loop, CaptureThread& visible, CaptureThread& infrared,
                      drivers::Turntable& table, rt::Clock& clock, const LoopRun& run) {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  std::signal(SIGHUP, on_stop_signal);  // a closed terminal stops the rig as cleanly as SIGTERM
  std::signal(SIGXFSZ, SIG_IGN);        // a file-size limit is a failed write, not the rig's death
  loop.pump_cameras_in_loop(run.virtual_clock);
  CycleSubscriber* recording = run.recorder != nullptr ? run.recorder : run.recording;
  if (recording != nullptr) loop.topic().subscribe(*recording);
  if (!run.virtual_clock) {
    visible.start_thread(clock, run.capture_rt);
    infrared.start_thread(clock, run.capture_rt);
  }
  LoopReport report;
  {
    const std::unique_ptr<LoopWatchdog> watchdog = watch_loop(loop, table, run);
    std::atomic<bool> loop_done{false};
    // Real time: the records go to this thread; on a virtual clock, to the loop's after each cycle.
    const auto drain = [&] {
      CycleRecord record;
      while (loop.records().pop(record)) {
        report.add(record);
        if (run.on_record) run.on_record(record);
        if (const std::string line = report.status_line(loop); !line.empty())
          std::cerr << line << "\n";
      }
    };
    std::thread status;
    if (!run.virtual_clock) {
      status = std::thread([&] {
        while (!loop_done.load()) {
          drain();
          rt::sleep_until_ns(rt::monotonic_ns() + 20'000'000);
        }
      });
    }
    // Last, so that the helper threads started above do not inherit the loop's priority and CPU:
    // a capture thread at the loop's priority would hold off the loop it feeds.
    for (const std::string& warning : rt::apply_rt(run.rt))
      std::cerr << "warning: " << warning << "\n";
    bool failure_told = false;
    for (std::uint64_t k = 0;
         (run.cycles == 0 || k < run.cycles) && !stop_signal.load() && loop.cycle(); ++k) {
      if (run.virtual_clock) drain();
      if (run.recorder != nullptr && !failure_told && !run.recorder->failure().empty()) {
        std::cerr << "recording stopped, tracking goes on: " << run.recorder->failure() << "\n";
        failure_told = true;
      }
    }
    loop_done.store(true);
    if (status.joinable()) status.join();
    drain();
  }
  table.disable();
  visible.stop_thread();
  infrared.stop_thread();
  if (recording != nullptr) loop.topic().unsubscribe(*recording);
  return report;
}

}  // namespace rgbt::rig
