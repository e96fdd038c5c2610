// Runs one tracking job and scores its output against the sequence's own ground truth.
#include "app/tracking_job.h"

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "base/json.h"
#include "eval/metrics.h"
#include "eval/report.h"
#include "eval/reset_metrics.h"
#include "eval/sequence_images.h"
#include "rig/session_folder.h"
#include "tracker/registry.h"

namespace rgbt::app {

using rig::complete_frames;
using rig::is_session;

namespace {

void check_inputs(const std::string& tracker, const Modalities& uses,
                  const eval::SequenceFiles& files) {
  const bool has_visible = !files.visible.empty();
  const bool has_infrared = !files.infrared.empty();
  const bool fusion = uses.visible && uses.infrared;
  if ((fusion && (has_visible || has_infrared)) || (uses.visible && has_visible) ||
      (uses.infrared && has_infrared)) {
    return;
  }
  throw std::invalid_argument(tracker + " needs " + (uses.visible ? "visible" : "infrared") +
                              " images; " + files.directory.string() + " has none");
}

}  // namespace

TrackingOutcome run_tracking_job(const TrackingJob& job) {
  TrackingOutcome outcome;
  outcome.sequence = job.sequence.filename().string();
  const eval::SequenceFiles files = eval::find_sequence_files(job.sequence);
  // An interrupted session's complete frames, before its ground truth is read.
  const bool session = is_session(job.sequence);
  const std::size_t available =
      session ? std::min(files.frames(), complete_frames(job.sequence, "track")) : files.frames();
  outcome.truth =
      eval::load_sequence_truth(job.sequence, outcome.protocol, session ? available : 0);
  const Box start = eval::initial_box(job.sequence, outcome.truth);
  const std::unique_ptr<Tracker> tracker = make_tracker(job.tracker, job.options);
  check_inputs(job.tracker, tracker->uses(), files);

  const std::size_t count = job.max_frames > 0 ? std::min(job.max_frames, available) : available;
  std::vector<FrameSet> decoded;
  FrameSet current;
  if (job.preload) {
    decoded.reserve(count);
    for (std::size_t i = 0; i < count; ++i) decoded.push_back(eval::decode_frame(files, i));
  }
  const eval::FrameSource frames = [&](std::size_t i) -> const FrameSet& {
    if (job.preload) return decoded[i];
    current = eval::decode_frame(files, i);
    return current;
  };
  if (job.reset_protocol) {
    if (!outcome.truth) {
      throw std::invalid_argument("the reset protocol needs ground truth; " +
                                  job.sequence.string() + " has none");
    }
    outcome.run = eval::run_with_resets(*tracker, frames, count, start, *outcome.truth);
  } else {
    outcome.run = eval::run_without_resets(*tracker, frames, count, start);
  }
  outcome.timing = eval::summarise_timing(outcome.run.step_ms);
  return outcome;
}

std::string score_members_json(const TrackingOutcome& outcome) {
  if (!outcome.truth) return "";
  if (eval::is_trajectory(outcome.run.rows)) {
    const eval::ResetScore score = eval::score_reset_runs({&*outcome.truth}, {&outcome.run.rows});
    return "\"accuracy\":" + base::json_number(score.accuracy) +
           ",\"failures\":" + std::to_string(score.failures) +
           ",\"eao\":" + base::json_number(score.eao);
  }
  std::vector<Box> boxes;
  for (const eval::ResultRow& row : outcome.run.rows) boxes.push_back(row.box);
  const eval::SequenceCurves curves = eval::count_hits(
      outcome.protocol, eval::measure_frames(outcome.protocol, *outcome.truth, boxes));
  return eval::score_members_json(outcome.protocol, eval::score_sequence(outcome.protocol, curves));
}

}  // namespace rgbt::app
