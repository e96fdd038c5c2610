// The console's view of the loop's records: a window of them and its percentiles, as JSON.
#include "operator/console/console_status.h"

#include <utility>

#include "tracker/track_state.h"

namespace rgbt::op {

using rig::CycleRecord;

namespace {

// {"p50","p99"} of a timing in the window, in microseconds.
nlohmann::json percentiles_us(const rt::HistogramCounts& window) {
  if (window.count == 0) return {{"p50", nullptr}, {"p99", nullptr}};
  return {{"p50", window.percentile_us(0.5)}, {"p99", window.percentile_us(0.99)}};
}

// The box the tracker started on and, on the simulated rig, how well it covered the true target
// on that very frame: how well the operator aimed, whatever the target did since.
nlohmann::json start_json(const CycleRecord& r) {
  nlohmann::json start = {{"cycle", r.cycle}, {"box", {r.box.x, r.box.y, r.box.w, r.box.h}}};
  if (r.truth_visible) start["overlap_with_truth"] = r.overlap;
  return start;
}

nlohmann::json tracker_json(const CycleRecord& r, const CycleRecord& started) {
  // A tracked cycle's state is the tracker's own: tracking, uncertain or lost.
  const char* state = r.idle ? "idle" : (r.tracked ? track_state_name(r.state) : "waiting");
  nlohmann::json tracker = {{"state", state}, {"cycle", r.cycle}};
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

ConsoleStatus::Reading ConsoleStatus::read(std::int64_t at_ns) const {
  Reading r;
  r.at_ns = at_ns;
  r.records = records_;
  if (figures_ == nullptr) return r;
  r.lateness = figures_->figure(rt::LoopFigure::lateness).read();
  r.compute = figures_->figure(rt::LoopFigure::compute).read();
  return r;
}

void ConsoleStatus::observe(const CycleRecord& record) {
  const std::lock_guard<std::mutex> lock(mutex_);
  ++records_;
  // The window opens at the first record, counted: the rate is of the records since then.
  if (!seen_) older_ = newer_ = read(record.deadline_ns);
  seen_ = true;
  latest_ = record;
  if (record.tracked || (record.idle && record.paired)) tracker_ = record;
  if (record.started) started_ = record;
  if (record.deadline_ns - newer_.at_ns >= window_ns) {
    older_ = std::move(newer_);
    newer_ = read(record.deadline_ns);
  }
}

nlohmann::json ConsoleStatus::json() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (!seen_) return {{"cycle", 0}};
  const Reading now = read(latest_.deadline_ns);
  const double span_s = static_cast<double>(now.at_ns - older_.at_ns) / 1e9;
  const calibration::DriftState& d = latest_.drift;
  const auto count = [this](rt::LoopCount c) {
    return figures_ != nullptr ? figures_->count(c) : 0;
  };
  return {
      {"cycle", latest_.cycle},
      {"loop_hz", span_s > 0 ? static_cast<double>(now.records - older_.records) / span_s : 0.0},
      {"lateness_us", percentiles_us(now.lateness.since(older_.lateness))},
      {"compute_us", percentiles_us(now.compute.since(older_.compute))},
      {"misses", count(rt::LoopCount::misses)},
      {"drops", count(rt::LoopCount::camera_drops) + count(rt::LoopCount::records_dropped)},
      {"unpaired", count(rt::LoopCount::unpaired)},
      {"tracker", tracker_json(tracker_, started_)},
      {"alignment",
       {{"known", d.known}, {"dx_px", d.dx}, {"dy_px", d.dy}, {"drifted", d.exceeded}}},
      {"hold", latest_.safety},
  };
}

}  // namespace rgbt::op
