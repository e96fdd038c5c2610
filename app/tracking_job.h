// One tracker on one sequence folder: decode, run (with or without resets), time, keep the truth.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "eval/dataset.h"
#include "eval/sequence_run.h"
#include "tracker/baselines/opencv_trackers.h"

namespace rgbt::app {

struct TrackingJob {
  std::string tracker;
  std::filesystem::path sequence;
  std::size_t max_frames = 0;  // 0: all
  bool reset_protocol = false;
  // Decode every frame before tracking starts (timing then excludes decoding and disk); a
  // dataset run decodes frame by frame instead, to bound memory on 8,000-frame sequences.
  bool preload = true;
  baselines::BaselineOptions options;
};

struct TrackingOutcome {
  std::string sequence;
  eval::SequenceRun run;
  eval::StepTiming timing;
  eval::Protocol protocol = eval::Protocol::rgbt234;
  std::optional<eval::SequenceTruth> truth;
};

TrackingOutcome run_tracking_job(const TrackingJob& job);

// The sequence's scores as JSON members ("mpr":…,"msr":… or, for a reset run, "accuracy",
// "failures", "eao"); empty without ground truth.
std::string score_members_json(const TrackingOutcome& outcome);

}  // namespace rgbt::app
