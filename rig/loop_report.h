// What the rig loop did, from its registry of figures (rt/loop_registry.h) and its latest cycle
// record: the status line once a second, the summary on exit and the --stats JSON. Runs off the
// RT thread; it may allocate.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "rig/rig_loop.h"

namespace rgbt::rig {

struct LoopFigures {
  std::uint64_t cycles = 0;
  std::uint64_t misses = 0;
  double lateness_us[3] = {0, 0, 0};  // p50, p99, max
  double compute_us[3] = {0, 0, 0};
  double tracker_us[2] = {0, 0};  // p50, p99 of the tracker's share
  std::uint64_t drops = 0;        // camera drops, frames without a free slot, records not published
  std::uint64_t unpaired = 0;     // CCD frames with no thermal frame young enough to use
  std::uint64_t thermal_reused = 0;      // tracked with a thermal frame from beyond the skew
  double thermal_age_ms[3] = {0, 0, 0};  // p50, p95, max of how far apart a pair was exposed
  std::uint64_t tracked = 0;
  double centre_error_px[2] = {0, 0};  // p50, p95
  double tracking_success = -1.0;  // tracked frames with overlap > 0.5 against the truth; sim only
  std::uint64_t losses = 0;        // times the tracker's state turned lost…
  std::uint64_t reacquisitions = 0;  // …and came back to tracking
  double seconds = 0.0;
  calibration::DriftState drift;  // the alignment as last watched
  double drift_us[2] = {0, 0};    // p50, max of a drift estimate stage's cost
};

// The figures as they stand in the loop's registry.
LoopFigures figures_of(const rt::LoopRegistry& registry);

class LoopReport {
 public:
  void add(const CycleRecord& record);
  // One status line when a second of loop time has passed since the last; empty otherwise.
  std::string status_line(const RigLoop& loop);
  LoopFigures figures(const RigLoop& loop) const;

 private:
  std::int64_t first_ns_ = 0;
  std::int64_t last_ns_ = 0;
  std::int64_t line_ns_ = 0;
  std::uint64_t cycles_at_line_ = 0;
  std::uint64_t cycles_ = 0;
  CycleRecord latest_;
};

std::string summary_text(const LoopFigures& f);
void write_stats_json(const std::filesystem::path& file, const LoopFigures& f);

}  // namespace rgbt::rig
