// One cycle of the rig: pair, track, servo, command, publish; and the safety rules around it.
#include "rig/rig_loop.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "calibration/turn_compensation.h"
#include "rt/monotonic_clock.h"
#include "tracker/box.h"

namespace rgbt::rig {

namespace {

// A thermal camera as fast as the loop has a frame within the skew of every CCD frame: one from
// beyond it arrived late, and the cycle runs on the CCD alone rather than on it. Moved for the
// turn, such frames (33 ms old) cost the real-time console test its target after a drag: 28–42%
// success, 100% without (docs/rig.md).
std::int64_t thermal_age_limit(const RigLoopConfig& config, const CaptureThread& thermal) {
  const double frames_per_cycle = static_cast<double>(thermal.camera().granted().fps) *
                                  static_cast<double>(config.period_ns) / 1e9;
  return frames_per_cycle >= 1.0 ? std::min(config.skew_ns, config.thermal_max_age_ns)
                                 : config.thermal_max_age_ns;
}

}  // namespace

RigLoop::RigLoop(rt::Clock& clock, CaptureThread& visible, CaptureThread& infrared,
                 Tracker& tracker, drivers::Turntable& table, drivers::AxisServo& servo,
                 const RigLoopConfig& config)
    : clock_(clock),
      visible_(visible),
      infrared_(infrared),
      tracker_(tracker),
      table_(table),
      servo_(servo),
      config_(config),
      thermal_(table, servo.config().focal_px, config.skew_ns, thermal_age_limit(config, infrared),
               infrared),
      wait_(config.wait, table.mechanics(), static_cast<double>(config.period_ns) / 1e9),
      loop_(clock, config.period_ns, config.phase_ns, figures_) {
  topic_.subscribe(records_);
}

void RigLoop::RecordQueue::on_cycle(const CycleSample& sample) {
  if (!ring.push(sample.record)) figures.tally(rt::LoopCount::records_dropped);
}

// The turntable runs only while the loop is healthy: both cameras delivering, deadlines kept.
const char* RigLoop::safety_check(std::int64_t now_ns) {
  const char* why = "";
  if (now_ns - visible_.last_frame_ns() > config_.camera_stall_ns) why = "CCD camera stalled";
  if (now_ns - infrared_.last_frame_ns() > config_.camera_stall_ns) why = "thermal camera stalled";
  if (recent_misses() >= config_.stop_after) why = "deadlines missed";
  // A latched fault (the e-stop) holds the table whatever the loop asks; it is the reason to show.
  if (table_.state() == drivers::TurntableState::fault) why = table_.stop_reason_literal();
  if (*why != '\0') {
    table_.disable();
  } else {
    table_.enable();
  }
  return why;
}

// Nothing seen this cycle: the servo holds its rate briefly and then stops the table, as for a
// target lost from view; a table left at its last rate would run to its limit.
void RigLoop::hold(const CycleRecord& record) {
  if (*record.safety == '\0' && !idle_)
    table_.set_rate(servo_.update({}, table_.angle_deg(), table_.angle_deg(), clock_.now_ns()));
}

// Every CCD frame is tracked; the thermal band is the newest frame young enough, moved for the
// table's turn, or absent (an empty image, which the tracker weighs 0 as a blind band).
void RigLoop::track(const CapturedFrame& v, const CapturedFrame* ir, CycleRecord& record) {
  const ThermalChoice thermal = thermal_.choose(v, ir);
  record.paired = thermal.frame != nullptr;
  record.thermal = thermal.use;
  record.thermal_age_ns = thermal.age_ns;
  record.thermal_shift_px = thermal.shift_px;
  record.visible_sequence = v.sequence;
  record.truth_visible = v.truth.visible;
  record.truth = {v.truth.x, v.truth.y, v.truth.w, v.truth.h};
  paired_sequence_ = v.sequence;
  if (record.paired) {
    record.infrared_sequence = ir->sequence;
  } else {
    figures_.tally(rt::LoopCount::unpaired);
  }
  if (idle_) return;                  // the table is the operator's, or holds
  if (!started_ && !record.paired) {  // the tracker starts on both bands
    hold(record);
    return;
  }
  const FrameSet pair{v.image, record.paired ? thermal.frame->image : cv::Mat()};
  TrackResult result;
  const std::int64_t tracking_from = rt::monotonic_ns();
  if (!started_) {
    if (!has_start_box_ && !v.truth.visible) return;  // nothing to start from yet
    result.box = has_start_box_ ? start_box_ : record.truth;
    result.confidence = 1.0;
    result.state = TrackState::tracking;
    tracker_.init(pair, result.box);
    thermal_.lost_target();
    last_state_ = TrackState::tracking;  // a new target: nothing was lost yet
    started_ = true;
    record.started = true;
  } else {
    result = tracker_.update(pair);
  }
  record.tracker_ns = rt::monotonic_ns() - tracking_from;
  if (drift_ != nullptr && record.paired) watch_drift(v, *ir, record);
  record.tracked = true;
  record.box = result.box;
  record.confidence = result.confidence;
  if (const std::optional<LearnedWeights> learned = tracker_.learned_weights()) {
    record.visible_weight = learned->modalities[0];
    record.infrared_weight = learned->modalities[1];
    record.patch_weights = summarise(learned->patches);
  }
  follow(result, v, record);
}

// The servo chases the box only while the tracker trusts it; otherwise the table waits for the
// target, holding or sweeping round where it was last tracked.
void RigLoop::follow(const TrackResult& result, const CapturedFrame& v, CycleRecord& record) {
  record.state = result.state;
  note_state(result.state);
  drivers::ServoObservation seen;
  seen.seen = result.state == TrackState::tracking;
  seen.confidence = result.confidence;
  seen.target_px = result.box.x - 1.0 + result.box.w / 2.0;
  seen.image_centre_px = v.image.cols / 2.0;
  seen.exposure_ns = v.timestamp_ns;
  record.centre_error_px = std::abs(seen.target_px - seen.image_centre_px);
  record.table_at_exposure_deg = table_.angle_at(v.timestamp_ns);
  if (seen.seen) {
    const double off_axis_deg =
        std::atan((seen.target_px - seen.image_centre_px) / servo_.config().focal_px) * 180.0 /
        std::numbers::pi;
    thermal_.saw_target(v.timestamp_ns, record.table_at_exposure_deg + off_axis_deg);
    wait_.saw_target(record.table_at_exposure_deg + off_axis_deg);
  }
  if (v.truth.visible) record.overlap = overlap(result.box, record.truth);
  if (*record.safety == '\0') {
    const double chase =
        servo_.update(seen, record.table_at_exposure_deg, table_.angle_deg(), clock_.now_ns());
    table_.set_rate(seen.seen ? chase : wait_.rate(table_.angle_deg()));
  }
}

// Losses and re-acquisitions, for the status line and --stats.
void RigLoop::note_state(TrackState state) {
  if (state == TrackState::lost && last_state_ != TrackState::lost)
    figures_.tally(rt::LoopCount::losses);
  if (state == TrackState::tracking && last_state_ == TrackState::lost)
    figures_.tally(rt::LoopCount::reacquisitions);
  last_state_ = state;
}

// A drift estimate under way runs one stage a cycle, and only then a due one starts on this pair
// unless the table's turning between the two exposures, focal · tan(Δθ), would read as
// misalignment.
void RigLoop::watch_drift(const CapturedFrame& v, const CapturedFrame& ir, CycleRecord& record) {
  const std::int64_t drift_from = rt::monotonic_ns();
  bool worked = drift_->advance();
  if (!worked && drift_->due(record.cycle)) {
    const double turned_px =
        calibration::turn_shift_px(servo_.config().focal_px, table_.angle_at(ir.timestamp_ns),
                                   table_.angle_at(v.timestamp_ns));
    worked = drift_->observe(v.image, ir.image, turned_px);
  }
  if (worked) record.drift_ns = rt::monotonic_ns() - drift_from;
  record.drift = drift_->state();
}

// The operator's command, at the start of a cycle. Taking the table from the tracker (stop, jog,
// home) leaves it idle until the next target; a new target restarts the tracker on its box.
void RigLoop::apply(const LoopCommand& command) {
  const bool retarget = command.kind == LoopCommandKind::target;
  idle_ = !retarget;
  started_ = false;
  if (retarget) {
    start_box_ = command.box;
    has_start_box_ = true;
  }
  if (command.kind == LoopCommandKind::stop_tracking || command.kind == LoopCommandKind::stop_table)
    table_.stop();
  jogging_ = command.kind == LoopCommandKind::jog;
  if (jogging_) {
    table_.set_rate(command.rate_deg_s);
    jog_until_ns_ = rt::monotonic_ns() + jog_hold_ns;
  }
  if (command.kind == LoopCommandKind::home) table_.home();
}

// The cycle into the registry: a few buckets and counters, whatever the cycle did.
void RigLoop::count(const CycleRecord& r) {
  using rt::LoopCount;
  using rt::LoopFigure;
  figures_.set(LoopCount::camera_drops, visible_.dropped() + infrared_.dropped());
  if (r.drift_ns > 0) figures_.add(LoopFigure::drift_stage, r.drift_ns);
  if (!r.tracked) return;
  figures_.tally(LoopCount::tracked);
  figures_.add(LoopFigure::tracker, r.tracker_ns);
  figures_.add(LoopFigure::centre_error, std::llround(r.centre_error_px * 1e6));
  if (r.paired) figures_.add(LoopFigure::thermal_age, std::abs(r.thermal_age_ns));
  if (r.thermal == ThermalUse::reused) figures_.tally(LoopCount::thermal_reused);
  if (!r.truth_visible) return;
  figures_.tally(LoopCount::truth_frames);
  if (r.overlap > 0.5 && r.state == TrackState::tracking) figures_.tally(LoopCount::successes);
}

std::uint64_t RigLoop::recent_misses() const {
  std::uint64_t n = 0;
  for (const std::uint8_t m : missed_) n += m;
  return n;
}

bool RigLoop::cycle() {
  const rt::CycleStart start = loop_.wait();
  heartbeat_ns_.store(rt::monotonic_ns(),
                      std::memory_order_release);  // real time, for the watchdog
  missed_[loop_.cycles() % miss_window] = start.skipped > 0 ? 1 : 0;
  CycleRecord record;
  record.cycle = start.cycle;
  record.deadline_ns = start.deadline_ns;
  record.lateness_ns = start.lateness_ns;
  record.skipped = start.skipped;
  record.compute_ns = loop_.last_compute_ns();
  LoopCommand command;
  while (commands_ != nullptr && commands_->receive(command)) apply(command);
  if (jogging_ && rt::monotonic_ns() > jog_until_ns_) {  // nobody holds the jog any more
    table_.stop();
    jogging_ = false;
  }
  if (pump_) {
    visible_.pump(start.deadline_ns);
    infrared_.pump(start.deadline_ns);
  }
  const CapturedFrame* ccd = visible_.newest();
  const bool fresh = visible_.fresh();
  const auto [v, ir] = closest_pair<CapturedFrame>(
      {ccd, visible_.previous()}, {infrared_.newest(), infrared_.previous()}, paired_sequence_);
  if (!fresh && visible_.ended()) {
    loop_.done();
    return false;
  }
  record.safety = safety_check(clock_.now_ns());
  const bool degraded = recent_misses() >= config_.degrade_after && loop_.cycles() % 2 == 1;
  if (v != nullptr && fresh && !degraded) track(*v, ir, record);
  record.table_deg = table_.angle_deg();
  record.idle = idle_;
  count(record);
  // The thermal frame goes out as the camera gave it, with its own time: a recorded session's
  // replay moves it again as this cycle did.
  topic_.publish({v != nullptr && fresh ? v : nullptr, ir, record});
  loop_.done();
  return true;
}

}  // namespace rgbt::rig
