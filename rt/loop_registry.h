// The loop's figures in one registry of fixed storage, kept by the loop's thread as it runs and
// read by every report of them: the status line, the summary and --stats, and the console's
// status. Each figure is a histogram (latency_histogram.h: one percentile convention), each count
// a counter; a reader on any thread sees them as they stand, never making the loop wait.
#pragma once

#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "rt/latency_histogram.h"

namespace rgbt::rt {

enum class LoopFigure : std::uint8_t {
  lateness,      // wake-up after the deadline
  compute,       // a cycle's work
  tracker,       // the tracker's share of a tracked cycle
  drift_stage,   // a drift estimate stage's share of its cycle
  thermal_age,   // how far apart a tracked pair's exposures were, either way
  centre_error,  // the target's centre from the image's, in micro-pixels (a pixel is 1000 "µs")
  count_
};

enum class LoopCount : std::uint8_t {
  cycles,           // run, not counting the deadlines missed
  misses,           // deadlines passed during an overrun
  camera_drops,     // frames the cameras dropped or had no free slot for
  records_dropped,  // cycle records the report could not take in time
  unpaired,         // CCD frames with no thermal frame young enough to use
  tracked,          // cycles that ran the tracker
  thermal_reused,   // tracked with a thermal frame from beyond the pairing skew
  truth_frames,     // simulation: tracked frames with a true box
  successes,        // … tracked by the tracker's own state, overlapping it by more than 0.5
  losses,           // times the tracker's state turned lost
  reacquisitions,   // times it came back from lost to tracking
  count_
};

template <typename E>
constexpr std::size_t index_of(E e) {
  return static_cast<std::size_t>(e);
}

class LoopRegistry {
 public:
  // The loop's thread only.
  void add(LoopFigure which, std::int64_t ns) { figures_[index_of(which)].add(ns); }
  void tally(LoopCount counter, std::uint64_t n = 1) { set(counter, count(counter) + n); }
  void set(LoopCount counter, std::uint64_t value) {
    counts_[index_of(counter)].store(value, std::memory_order_relaxed);
  }

  // Any thread.
  const LatencyHistogram& figure(LoopFigure which) const { return figures_[index_of(which)]; }
  std::uint64_t count(LoopCount counter) const {
    return counts_[index_of(counter)].load(std::memory_order_relaxed);
  }

 private:
  std::array<LatencyHistogram, index_of(LoopFigure::count_)> figures_{};
  std::array<std::atomic<std::uint64_t>, index_of(LoopCount::count_)> counts_{};
};

}  // namespace rgbt::rt
