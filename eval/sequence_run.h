// Runs a tracker over a sequence, without resets or under VOT's reset protocol, timing each step.
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include "eval/box_file.h"
#include "eval/dataset.h"
#include "tracker/tracker.h"

namespace rgbt::eval {

// Frames by index; the run times only init() and update(), never the source.
using FrameSource = std::function<const FrameSet&(std::size_t index)>;

struct SequenceRun {
  std::vector<ResultRow> rows;  // boxes; a reset run also writes VOT's codes
  std::vector<double> step_ms;  // one per init() or update()
  // One per frame from a tracker that learns weights (a run without resets), else empty.
  std::vector<LearnedWeights> weights;
  // One per frame of a run without resets: the tracker's confidence and state (the given box of
  // the first frame is certain).
  std::vector<double> confidence;
  std::vector<TrackState> states;
  int failures = 0;
};

// Frames before re-initialising after a failure, as in VOT's supervised experiment.
inline constexpr std::size_t reinit_delay = 5;

// The tracker starts from `start` on frame 0 and reports a box for every frame.
SequenceRun run_without_resets(Tracker& tracker, const FrameSource& frames, std::size_t count,
                               const Box& start);

// A frame whose box does not overlap the ground truth at all is a failure ("2"); the tracker is
// re-initialised on the ground truth `reinit_delay` frames later ("1"), frames between are "0".
SequenceRun run_with_resets(Tracker& tracker, const FrameSource& frames, std::size_t count,
                            const Box& start, const SequenceTruth& truth);

struct StepTiming {
  double fps = 0.0;
  double mean_ms = 0.0;
  double p99_ms = 0.0;
};

StepTiming summarise_timing(const std::vector<double>& step_ms);

}  // namespace rgbt::eval
