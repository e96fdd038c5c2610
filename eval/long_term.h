// Long-term scores of a tracker that says on every frame how sure it is of its box: precision,
// recall and F-score over confidence thresholds, as VOT's long-term challenge defines them, and
// how many frames it takes to re-acquire the target after each return into view.
#pragma once

#include <optional>
#include <vector>

#include "eval/dataset.h"
#include "tracker/box.h"

namespace rgbt::eval {

// The thresholds the curves are sampled at: 0, 0.01, …, 1 (confidences lie in [0, 1]).
const std::vector<double>& confidence_thresholds();

// One sequence at each threshold τ. Precision: the mean overlap over the frames the tracker
// reports (confidence ≥ τ), a reported frame without the target counting 0; NaN where it reports
// none. Recall: the mean overlap over the frames that show the target, an unreported one
// counting 0. The first frame, whose box is given, is left out.
struct LongTermCurves {
  std::vector<double> precision;
  std::vector<double> recall;
};

LongTermCurves long_term_curves(const SequenceTruth& truth, const std::vector<Box>& boxes,
                                const std::vector<double>& confidence);

// Many sequences: precision and recall averaged over sequences at each threshold (precision over
// those that report any frame there), F = 2PR / (P + R), and the F-score, F's largest value.
struct LongTermScore {
  std::vector<double> precision;
  std::vector<double> recall;
  std::vector<double> f;
  double f_score = 0.0;
  double threshold = 0.0;  // where F is largest
  double precision_at = 0.0;
  double recall_at = 0.0;
};

LongTermScore long_term_score(const std::vector<const LongTermCurves*>& sequences);

// What a return of the target cost: it comes back into view on frame `returned` (0-based, after
// at least one frame without it) and the box is back on it (overlap above 0.5 at a confidence of
// at least `threshold`) `delay` frames later, or never before it leaves again or the sequence
// ends.
struct Reacquisition {
  std::size_t returned = 0;
  std::optional<std::size_t> delay;
};

std::vector<Reacquisition> reacquisitions(const SequenceTruth& truth, const std::vector<Box>& boxes,
                                          const std::vector<double>& confidence, double threshold);

}  // namespace rgbt::eval
