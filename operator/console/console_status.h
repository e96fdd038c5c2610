// What the console shows of the loop: its lateness and compute over the last ten to twenty seconds
// and its counters, from the loop's registry (rt/loop_registry.h); its rate, from the records'
// deadlines; and the latest cycle's record; written as the JSON of /api/status and /events.
#pragma once

#include <mutex>
#include <nlohmann/json.hpp>

#include "rig/cycle_topic.h"
#include "rt/loop_registry.h"

namespace rgbt::op {

class ConsoleStatus {
 public:
  // Before the first record: the running loop's registry.
  void figures_from(const rt::LoopRegistry* figures) { figures_ = figures; }
  // The drain thread, once a record.
  void observe(const rig::CycleRecord& record);

  // Any console thread: {"cycle","loop_hz","lateness_us","compute_us","misses","drops",
  // "unpaired","tracker","alignment","hold"}; the table and the recording are added by the
  // console, which knows them.
  nlohmann::json json() const;

 private:
  // The registry as it stood at a moment of loop time: what a window's figures are counted from.
  struct Reading {
    std::int64_t at_ns = 0;
    std::uint64_t records = 0;  // observed so far
    rt::HistogramCounts lateness;
    rt::HistogramCounts compute;
  };
  Reading read(std::int64_t at_ns) const;

  static constexpr std::int64_t window_ns = 10'000'000'000;
  mutable std::mutex mutex_;
  const rt::LoopRegistry* figures_ = nullptr;
  // The window runs from `older_` (10–20 s of loop time ago) to now; every 10 s it moves on.
  Reading older_;
  Reading newer_;
  bool seen_ = false;
  std::uint64_t records_ = 0;
  rig::CycleRecord latest_;
  // The last cycle that tracked, or idled on a new pair: a cycle without one says nothing of the
  // tracker or the true box.
  rig::CycleRecord tracker_;
  rig::CycleRecord
      started_;  // the last cycle the tracker started on: where the operator's box landed
};

}  // namespace rgbt::op
