// The fixed-period loop's clockwork: absolute deadlines, wake-up lateness and compute time into
// the loop's registry, and on an overrun the missed deadlines counted and skipped, never made up
// in a burst.
#pragma once

#include <cstdint>

#include "rt/clock.h"
#include "rt/loop_registry.h"

namespace rgbt::rt {

struct CycleStart {
  std::uint64_t cycle = 0;  // counts deadlines, skipped ones included
  std::int64_t deadline_ns = 0;
  std::int64_t lateness_ns = 0;  // woke this long after the deadline
  std::uint64_t skipped = 0;     // deadlines passed during the previous cycle's overrun
};

class PeriodicLoop {
 public:
  // The first deadline is `phase_ns` after the first wait(), so the set-up before it (locking
  // memory, starting threads) is not counted as the first cycle's lateness. Compute time is
  // measured on `work` (the real clock, so a replay on a virtual clock still reports what the work
  // costs).
  PeriodicLoop(Clock& clock, std::int64_t period_ns, std::int64_t phase_ns, LoopRegistry& figures,
               Clock& work = monotonic_clock());

  // Sleeps until the next deadline still ahead. A cycle that overran past deadlines counts them
  // as missed and starts at the first deadline after now.
  CycleStart wait();
  // The end of this cycle's work.
  void done();

  std::int64_t period_ns() const { return period_ns_; }
  std::uint64_t cycles() const { return cycles_; }
  std::uint64_t misses() const { return figures_.count(LoopCount::misses); }
  std::uint64_t miss_streak() const { return miss_streak_; }  // consecutive cycles that overran
  std::int64_t last_compute_ns() const { return last_compute_ns_; }

 private:
  Clock& clock_;
  Clock& work_;
  LoopRegistry& figures_;
  std::int64_t period_ns_;
  std::int64_t phase_ns_;
  std::int64_t deadline_ns_ = 0;
  std::uint64_t cycle_ = 0;
  std::uint64_t cycles_ = 0;
  std::uint64_t miss_streak_ = 0;
  std::int64_t work_started_ns_ = 0;
  std::int64_t last_compute_ns_ = 0;
};

inline PeriodicLoop::PeriodicLoop(Clock& clock, std::int64_t period_ns, std::int64_t phase_ns,
                                  LoopRegistry& figures, Clock& work)
    : clock_(clock), work_(work), figures_(figures), period_ns_(period_ns), phase_ns_(phase_ns) {}

inline CycleStart PeriodicLoop::wait() {
  CycleStart start;
  const std::int64_t now = clock_.now_ns();
  if (cycles_ == 0) deadline_ns_ = now + phase_ns_ - period_ns_;
  std::int64_t next = deadline_ns_ + period_ns_;
  if (cycles_ > 0 && now > next) {
    start.skipped = static_cast<std::uint64_t>((now - next) / period_ns_ + 1);
    next += static_cast<std::int64_t>(start.skipped) * period_ns_;
    figures_.tally(LoopCount::misses, start.skipped);
    ++miss_streak_;
  } else {
    miss_streak_ = 0;
  }
  cycle_ += start.skipped + 1;
  deadline_ns_ = next;
  clock_.sleep_until_ns(next);
  const std::int64_t woke = clock_.now_ns();
  start.cycle = cycle_;
  start.deadline_ns = next;
  start.lateness_ns = woke - next;
  figures_.add(LoopFigure::lateness, start.lateness_ns);
  ++cycles_;
  figures_.set(LoopCount::cycles, cycles_);
  work_started_ns_ = work_.now_ns();
  return start;
}

inline void PeriodicLoop::done() {
  last_compute_ns_ = work_.now_ns() - work_started_ns_;
  figures_.add(LoopFigure::compute, last_compute_ns_);
}

}  // namespace rgbt::rt
