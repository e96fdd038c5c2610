// Long-term precision, recall and F-score over confidence thresholds, and re-acquisition delays.
#include "eval/long_term.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "eval/metrics.h"

namespace rgbt::eval {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
// A box is back on the target where it overlaps the truth as a "good" frame does.
constexpr double on_target_overlap = 0.5;

bool shows_target(const SequenceTruth& truth, std::size_t frame) {
  return !valid_truths(truth, frame).empty();
}

// The frame's overlap with the truth: 0 without the target or without a box.
double frame_overlap(const SequenceTruth& truth, std::size_t frame, const Box& box) {
  const double o = overlap_with_truth(truth, frame, box);
  return std::isnan(o) ? 0.0 : o;
}

}  // namespace

const std::vector<double>& confidence_thresholds() {
  static const std::vector<double> thresholds = [] {
    std::vector<double> t(101);
    for (std::size_t i = 0; i < t.size(); ++i) t[i] = static_cast<double>(i) / 100.0;
    return t;
  }();
  return thresholds;
}

LongTermCurves long_term_curves(const SequenceTruth& truth, const std::vector<Box>& boxes,
                                const std::vector<double>& confidence) {
  const std::vector<double>& thresholds = confidence_thresholds();
  const std::size_t frames = std::min({boxes.size(), confidence.size(), truth.frames()});
  LongTermCurves curves;
  curves.precision.assign(thresholds.size(), nan);
  curves.recall.assign(thresholds.size(), 0.0);
  std::size_t with_target = 0;
  for (std::size_t i = 1; i < frames; ++i) with_target += shows_target(truth, i) ? 1 : 0;
  for (std::size_t t = 0; t < thresholds.size(); ++t) {
    double reported_overlap = 0.0;
    std::size_t reported = 0;
    for (std::size_t i = 1; i < frames; ++i) {
      if (confidence[i] < thresholds[t]) continue;
      reported_overlap += frame_overlap(truth, i, boxes[i]);
      ++reported;
    }
    if (reported > 0) curves.precision[t] = reported_overlap / static_cast<double>(reported);
    // Only frames that show the target have a nonzero overlap, so the same sum is recall's.
    if (with_target > 0) curves.recall[t] = reported_overlap / static_cast<double>(with_target);
  }
  return curves;
}

LongTermScore long_term_score(const std::vector<const LongTermCurves*>& sequences) {
  const std::size_t count = confidence_thresholds().size();
  LongTermScore score;
  score.precision.assign(count, nan);
  score.recall.assign(count, 0.0);
  score.f.assign(count, 0.0);
  for (std::size_t t = 0; t < count; ++t) {
    double precision = 0.0;
    double recall = 0.0;
    std::size_t reporting = 0;
    for (const LongTermCurves* s : sequences) {
      recall += s->recall[t];
      if (std::isnan(s->precision[t])) continue;
      precision += s->precision[t];
      ++reporting;
    }
    if (sequences.empty()) continue;
    score.recall[t] = recall / static_cast<double>(sequences.size());
    if (reporting == 0) continue;
    score.precision[t] = precision / static_cast<double>(reporting);
    const double sum = score.precision[t] + score.recall[t];
    score.f[t] = sum > 0.0 ? 2.0 * score.precision[t] * score.recall[t] / sum : 0.0;
    if (score.f[t] > score.f_score) {
      score.f_score = score.f[t];
      score.threshold = confidence_thresholds()[t];
      score.precision_at = score.precision[t];
      score.recall_at = score.recall[t];
    }
  }
  return score;
}

std::vector<Reacquisition> reacquisitions(const SequenceTruth& truth, const std::vector<Box>& boxes,
                                          const std::vector<double>& confidence, double threshold) {
  const std::size_t frames = std::min({boxes.size(), confidence.size(), truth.frames()});
  std::vector<Reacquisition> found;
  for (std::size_t i = 1; i < frames; ++i) {
    if (!shows_target(truth, i) || shows_target(truth, i - 1)) continue;
    Reacquisition r{i, std::nullopt};
    for (std::size_t k = i; k < frames && shows_target(truth, k); ++k) {
      if (confidence[k] >= threshold && frame_overlap(truth, k, boxes[k]) > on_target_overlap) {
        r.delay = k - i;
        break;
      }
    }
    found.push_back(r);
  }
  return found;
}

}  // namespace rgbt::eval
