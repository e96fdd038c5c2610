// VOT-style Accuracy, Robustness and EAO, scored from reset-protocol trajectories.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "eval/box_file.h"
#include "eval/dataset.h"

namespace rgbt::eval {

// Frames from each initialisation (the initialisation frame included) left out of accuracy.
inline constexpr std::size_t accuracy_burn_in = 10;

struct ResetSequenceScore {
  double accuracy = 0.0;  // NaN when no frame counted
  std::size_t accuracy_frames = 0;
  int failures = 0;
  std::size_t frames = 0;
};

// Overlap with the frame's ground truths (max over modalities) for every row of the trajectory;
// accuracy skips the burn-in, codes and frames without valid truth.
ResetSequenceScore score_trajectory(const SequenceTruth& truth, const std::vector<ResultRow>& rows);

// The no-reset stretches a trajectory holds: from each initialisation to its failure or the end.
struct Segment {
  std::vector<double> overlaps;  // the initialisation frame counts as 1 (the box is the truth)
  bool failed = false;           // ends on a failure frame, whose overlap is 0
};

std::vector<Segment> segments_of(const SequenceTruth& truth, const std::vector<ResultRow>& rows);

// Expected average overlap Φ(Ns) for Ns = 1..max_length: the mean over segments of the average
// overlap on their first Ns frames; a failed segment counts with zeros after its failure, a
// segment that ended with the sequence only while it is at least Ns long.
std::vector<double> expected_overlap_curve(const std::vector<Segment>& segments,
                                           std::size_t max_length);

// VOT's interval: around the mode of a Gaussian kernel density of the sequence lengths, grown
// toward the denser side until it holds half the mass. 1-based, inclusive.
struct EaoInterval {
  std::size_t low = 1;
  std::size_t high = 1;
};
EaoInterval eao_interval(const std::vector<std::size_t>& sequence_lengths);

struct ResetScore {
  double accuracy = 0.0;    // mean overlap over every counted frame of all sequences
  double robustness = 0.0;  // failures per sequence
  double failures_per_100_frames = 0.0;
  int failures = 0;
  double eao = 0.0;
  EaoInterval interval;
  std::vector<double> eao_curve;
};

ResetScore score_reset_runs(const std::vector<const SequenceTruth*>& truths,
                            const std::vector<const std::vector<ResultRow>*>& trajectories);

}  // namespace rgbt::eval
