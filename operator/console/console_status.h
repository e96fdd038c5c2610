// What the console shows of the loop: the last ten seconds of cycle records (rate, lateness and
// compute percentiles), the loop's counters and the latest cycle, taken off the RT thread as the
// status line takes them, and written as the JSON of /api/status and /events.
#pragma once

#include <deque>
#include <mutex>
#include <nlohmann/json.hpp>

#include "rig/cycle_topic.h"

namespace rgbt::op {

// The loop's counters when a record was taken (misses, drops, unpaired), read where the status
// line reads them: on the thread that drains the records.
struct LoopCounters {
  std::uint64_t misses = 0;
  std::uint64_t drops = 0;
  std::uint64_t unpaired = 0;
};

class ConsoleStatus {
 public:
  // The drain thread, once a record.
  void observe(const rig::CycleRecord& record, const LoopCounters& counters);

  // Any console thread: {"cycle","loop_hz","lateness_us","compute_us","misses","drops",
  // "unpaired","tracker","alignment","hold"}; the table and the recording are added by the
  // console, which knows them.
  nlohmann::json json() const;

 private:
  static constexpr std::int64_t window_ns = 10'000'000'000;
  mutable std::mutex mutex_;
  std::deque<rig::CycleRecord> recent_;  // the last window_ns of loop time
  // The last cycle that tracked, or idled on a new pair: a cycle without one says nothing of the
  // tracker or the true box.
  rig::CycleRecord tracker_;
  rig::CycleRecord
      started_;  // the last cycle the tracker started on: where the operator's box landed
  LoopCounters counters_;
};

}  // namespace rgbt::op
