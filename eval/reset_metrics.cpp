// Accuracy, Robustness and EAO from VOT trajectories, following the VOT challenge's definitions.
#include "eval/reset_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "eval/metrics.h"

namespace rgbt::eval {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

using Kind = ResultRow::Kind;

// Mean of the first `ns` overlaps, zeros past the end of a failed segment, NaN frames left out.
double average_overlap(const Segment& segment, std::size_t ns) {
  double sum = 0.0;
  std::size_t counted = 0;
  for (std::size_t i = 0; i < ns; ++i) {
    const double o = i < segment.overlaps.size() ? segment.overlaps[i] : 0.0;
    if (std::isnan(o)) continue;
    sum += o;
    ++counted;
  }
  return counted > 0 ? sum / static_cast<double>(counted) : nan;
}

std::vector<double> length_density(const std::vector<std::size_t>& lengths, std::size_t range) {
  const double n = static_cast<double>(lengths.size());
  const double mean = std::accumulate(lengths.begin(), lengths.end(), 0.0) / n;
  double variance = 0.0;
  for (std::size_t l : lengths)
    variance += (static_cast<double>(l) - mean) * (static_cast<double>(l) - mean);
  const double sigma = std::sqrt(variance / std::max(1.0, n - 1.0));
  // Silverman's rule of thumb, never narrower than one frame.
  const double bandwidth = std::max(1.0, 1.06 * sigma * std::pow(n, -0.2));
  std::vector<double> density(range + 1, 0.0);  // index = length; index 0 unused
  for (std::size_t x = 1; x <= range; ++x) {
    for (std::size_t l : lengths) {
      const double z = (static_cast<double>(x) - static_cast<double>(l)) / bandwidth;
      density[x] += std::exp(-0.5 * z * z);
    }
  }
  const double total = std::accumulate(density.begin(), density.end(), 0.0);
  for (double& d : density) d /= total;
  return density;
}

}  // namespace

ResetSequenceScore score_trajectory(const SequenceTruth& truth,
                                    const std::vector<ResultRow>& rows) {
  ResetSequenceScore score;
  score.frames = std::min(rows.size(), truth.frames());
  double sum = 0.0;
  std::size_t burn_in_left = 0;
  for (std::size_t i = 0; i < score.frames; ++i) {
    const ResultRow& row = rows[i];
    if (row.kind == Kind::initialised) burn_in_left = accuracy_burn_in;
    if (row.kind == Kind::failure) ++score.failures;
    const bool in_burn_in = burn_in_left > 0;
    if (burn_in_left > 0) --burn_in_left;
    if (row.kind != Kind::box || in_burn_in) continue;
    const double o = overlap_with_truth(truth, i, row.box);
    if (std::isnan(o)) continue;
    sum += o;
    ++score.accuracy_frames;
  }
  score.accuracy =
      score.accuracy_frames > 0 ? sum / static_cast<double>(score.accuracy_frames) : nan;
  return score;
}

std::vector<Segment> segments_of(const SequenceTruth& truth, const std::vector<ResultRow>& rows) {
  std::vector<Segment> segments;
  bool open = false;
  const std::size_t frames = std::min(rows.size(), truth.frames());
  for (std::size_t i = 0; i < frames; ++i) {
    const ResultRow& row = rows[i];
    if (row.kind == Kind::initialised) {
      segments.push_back({{1.0}, false});
      open = true;
      continue;
    }
    if (!open) continue;
    if (row.kind == Kind::failure) {
      segments.back().overlaps.push_back(0.0);
      segments.back().failed = true;
      open = false;
    } else if (row.kind == Kind::box) {
      segments.back().overlaps.push_back(overlap_with_truth(truth, i, row.box));
    }
  }
  return segments;
}

std::vector<double> expected_overlap_curve(const std::vector<Segment>& segments,
                                           std::size_t max_length) {
  std::vector<double> curve(max_length, nan);
  for (std::size_t ns = 1; ns <= max_length; ++ns) {
    double sum = 0.0;
    std::size_t counted = 0;
    for (const Segment& segment : segments) {
      if (!segment.failed && segment.overlaps.size() < ns) continue;
      const double average = average_overlap(segment, ns);
      if (std::isnan(average)) continue;
      sum += average;
      ++counted;
    }
    if (counted > 0) curve[ns - 1] = sum / static_cast<double>(counted);
  }
  return curve;
}

EaoInterval eao_interval(const std::vector<std::size_t>& sequence_lengths) {
  if (sequence_lengths.empty()) return {};
  const std::size_t longest = *std::max_element(sequence_lengths.begin(), sequence_lengths.end());
  const std::vector<double> density = length_density(sequence_lengths, 2 * longest);
  const auto mode = static_cast<std::size_t>(
      std::distance(density.begin(), std::max_element(density.begin() + 1, density.end())));
  EaoInterval interval{mode, mode};
  double mass = density[mode];
  while (mass < 0.5) {
    const double left = interval.low > 1 ? density[interval.low - 1] : -1.0;
    const double right = interval.high + 1 < density.size() ? density[interval.high + 1] : -1.0;
    if (left >= right) {
      mass += density[--interval.low];
    } else {
      mass += density[++interval.high];
    }
  }
  return interval;
}

ResetScore score_reset_runs(const std::vector<const SequenceTruth*>& truths,
                            const std::vector<const std::vector<ResultRow>*>& trajectories) {
  ResetScore score;
  std::vector<Segment> segments;
  std::vector<std::size_t> lengths;
  double accuracy_sum = 0.0;
  std::size_t accuracy_sequences = 0;
  std::size_t frames = 0;
  for (std::size_t s = 0; s < truths.size(); ++s) {
    const ResetSequenceScore one = score_trajectory(*truths[s], *trajectories[s]);
    if (!std::isnan(one.accuracy)) {
      accuracy_sum += one.accuracy;
      ++accuracy_sequences;
    }
    score.failures += one.failures;
    frames += one.frames;
    lengths.push_back(one.frames);
    const std::vector<Segment> more = segments_of(*truths[s], *trajectories[s]);
    segments.insert(segments.end(), more.begin(), more.end());
  }
  const double sequences = static_cast<double>(truths.size());
  score.accuracy =
      accuracy_sequences > 0 ? accuracy_sum / static_cast<double>(accuracy_sequences) : nan;
  score.robustness = sequences > 0 ? score.failures / sequences : nan;
  score.failures_per_100_frames =
      frames > 0 ? 100.0 * score.failures / static_cast<double>(frames) : nan;
  score.interval = eao_interval(lengths);
  score.eao_curve = expected_overlap_curve(segments, score.interval.high);
  double eao_sum = 0.0;
  std::size_t eao_points = 0;
  for (std::size_t ns = score.interval.low; ns <= score.interval.high; ++ns) {
    if (std::isnan(score.eao_curve[ns - 1])) continue;
    eao_sum += score.eao_curve[ns - 1];
    ++eao_points;
  }
  score.eao = eao_points > 0 ? eao_sum / static_cast<double>(eao_points) : nan;
  return score;
}

}  // namespace rgbt::eval
