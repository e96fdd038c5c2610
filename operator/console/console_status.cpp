// The console's view of the loop's records: a window of them and its percentiles, as JSON.
#include "operator/console/console_status.h"

#include <algorithm>
#include <vector>

namespace rgbt::op {

using rig::CycleRecord;

namespace {

// {"p50","p99"} of one of the records' timings, in microseconds.
nlohmann::json percentiles_us(const std::deque<CycleRecord>& records,
                              std::int64_t CycleRecord::*timing) {
  std::vector<std::int64_t> values;
  values.reserve(records.size());
  for (const CycleRecord& r : records) values.push_back(r.*timing);
  if (values.empty()) return {{"p50", nullptr}, {"p99", nullptr}};
  std::sort(values.begin(), values.end());
  const auto at = [&values](double p) {
    return static_cast<double>(
               values[static_cast<std::size_t>(p * static_cast<double>(values.size() - 1))]) /
           1000.0;
  };
  return {{"p50", at(0.5)}, {"p99", at(0.99)}};
}

// The box the tracker started on and, on the simulated rig, how well it covered the true target
// on that very frame: how well the operator aimed, whatever the target did since.
nlohmann::json start_json(const CycleRecord& r) {
  nlohmann::json start = {{"cycle", r.cycle}, {"box", {r.box.x, r.box.y, r.box.w, r.box.h}}};
  if (r.truth_visible) start["overlap_with_truth"] = r.overlap;
  return start;
}

nlohmann::json tracker_json(const CycleRecord& r, const CycleRecord& started) {
  nlohmann::json tracker = {{"state", r.idle ? "idle" : (r.tracked ? "tracking" : "waiting")},
                            {"cycle", r.cycle}};
  if (started.started) tracker["started"] = start_json(started);
  if (r.truth_visible) tracker["truth_box"] = {r.truth.x, r.truth.y, r.truth.w, r.truth.h};
  if (!r.tracked) return tracker;
  tracker["box"] = {r.box.x, r.box.y, r.box.w, r.box.h};
  tracker["confidence"] = r.confidence;
  tracker["weights"] = {{"visible", r.visible_weight}, {"infrared", r.infrared_weight}};
  if (r.truth_visible) tracker["overlap_with_truth"] = r.overlap;
  return tracker;
}

}  // namespace

void ConsoleStatus::observe(const CycleRecord& record, const LoopCounters& counters) {
  const std::lock_guard<std::mutex> lock(mutex_);
  recent_.push_back(record);
  if (record.tracked || (record.idle && record.paired)) tracker_ = record;
  if (record.started) started_ = record;
  while (record.deadline_ns - recent_.front().deadline_ns > window_ns) recent_.pop_front();
  counters_ = counters;
}

nlohmann::json ConsoleStatus::json() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (recent_.empty()) return {{"cycle", 0}};
  const CycleRecord& latest = recent_.back();
  const double span_s = static_cast<double>(latest.deadline_ns - recent_.front().deadline_ns) / 1e9;
  const calibration::DriftState& d = latest.drift;
  return {
      {"cycle", latest.cycle},
      {"loop_hz", span_s > 0 ? static_cast<double>(recent_.size() - 1) / span_s : 0.0},
      {"lateness_us", percentiles_us(recent_, &CycleRecord::lateness_ns)},
      {"compute_us", percentiles_us(recent_, &CycleRecord::compute_ns)},
      {"misses", counters_.misses},
      {"drops", counters_.drops},
      {"unpaired", counters_.unpaired},
      {"tracker", tracker_json(tracker_, started_)},
      {"alignment",
       {{"known", d.known}, {"dx_px", d.dx}, {"dy_px", d.dy}, {"drifted", d.exceeded}}},
      {"hold", latest.safety},
  };
}

}  // namespace rgbt::op
