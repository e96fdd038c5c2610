// The benchmarks' precision and success metrics: per-frame errors, curves and their summaries.
#pragma once

#include <string>
#include <vector>

#include "eval/dataset.h"
#include "tracker/box.h"

namespace rgbt::eval {

// Intersection over union as the toolkits compute it (tracker/box.h: the rig's loop uses it too).
using rgbt::overlap;

// The frame's ground-truth boxes, visible first; a modality without a row or a valid box is
// left out, so an empty list means the target is absent.
std::vector<const Box*> valid_truths(const SequenceTruth& truth, std::size_t frame);

// The best overlap of a box with the frame's ground truths (max over modalities, NaN skipped).
double overlap_with_truth(const SequenceTruth& truth, std::size_t frame, const Box& box);

// Per-frame measures after the protocol's conventions (modality min/max, replacements).
// A NaN measure never counts as a hit; a frame with invalid ground truth holds -1.
struct FrameMeasures {
  std::vector<double> centre_error;      // pixels
  std::vector<double> normalized_error;  // centre offsets divided by the ground truth's w and h
  std::vector<double> overlap;
};

FrameMeasures measure_frames(Protocol protocol, const SequenceTruth& truth,
                             const std::vector<Box>& results);

// Curves sampled at fixed thresholds; each value is the fraction of frames counted a hit.
struct Curves {
  std::vector<double> precision;             // at 0, 1, …, 50 px
  std::vector<double> normalized_precision;  // at 0, 0.01, …, 0.5
  std::vector<double> success;               // at the protocol's overlap thresholds
};

struct Score {
  double pr = 0.0;   // RGBT234: MPR; GTOT and LasHeR: PR
  double npr = 0.0;  // LasHeR only
  double sr = 0.0;   // RGBT234: MSR; GTOT and LasHeR: SR
  std::size_t frames = 0;
  Curves curves;
};

const std::vector<double>& precision_thresholds();
const std::vector<double>& normalized_precision_thresholds();
const std::vector<double>& success_thresholds(Protocol protocol);

// Curves of one sequence; `hits` counts are kept so that protocols which pool frames can sum.
struct SequenceCurves {
  std::size_t frames = 0;
  std::vector<double> precision_hits;
  std::vector<double> normalized_precision_hits;
  std::vector<double> success_hits;
};

SequenceCurves count_hits(Protocol protocol, const FrameMeasures& measures);

// One sequence scored on its own.
Score score_sequence(Protocol protocol, const SequenceCurves& curves);

// Many sequences: per-sequence fractions averaged (RGBT234, LasHeR) or frames pooled (GTOT).
Score score_sequences(Protocol protocol, const std::vector<const SequenceCurves*>& sequences);

}  // namespace rgbt::eval
