// Long-term precision, recall and F-score, and re-acquisition delays, on sequences worked by hand.
#include "eval/long_term.h"

#include <gtest/gtest.h>

namespace rgbt::eval {
namespace {

// 11 frames of a 10 × 10 target; it is out of view on frames 4 to 6.
SequenceTruth leaving_target() {
  SequenceTruth truth{"leaves", {}, std::vector<Box>(11, Box{1, 1, 10, 10}), {}};
  for (std::size_t i = 4; i <= 6; ++i) truth.visible[i] = absent_target();
  return truth;
}

std::size_t at(double threshold) { return static_cast<std::size_t>(threshold * 100.0 + 0.5); }

TEST(LongTerm, ATrackerThatSaysWhenTheTargetIsGoneScoresOne) {
  const SequenceTruth truth = leaving_target();
  const std::vector<Box> boxes(11, Box{1, 1, 10, 10});
  std::vector<double> confidence(11, 1.0);
  for (std::size_t i = 4; i <= 6; ++i) confidence[i] = 0.0;
  const LongTermCurves curves = long_term_curves(truth, boxes, confidence);
  EXPECT_DOUBLE_EQ(curves.precision[at(0.5)], 1.0);
  EXPECT_DOUBLE_EQ(curves.recall[at(0.5)], 1.0);
  // At 0 every frame is reported: the three without the target count 0 in precision.
  EXPECT_DOUBLE_EQ(curves.precision[0], 7.0 / 10.0);
  const LongTermScore score = long_term_score({&curves});
  EXPECT_DOUBLE_EQ(score.f_score, 1.0);
  EXPECT_DOUBLE_EQ(score.threshold, 0.01);
}

TEST(LongTerm, ATrackerSureOfEveryFrameLosesPrecisionNotRecall) {
  const SequenceTruth truth = leaving_target();
  const LongTermCurves curves =
      long_term_curves(truth, std::vector<Box>(11, Box{1, 1, 10, 10}), std::vector<double>(11, 1));
  const LongTermScore score = long_term_score({&curves});
  EXPECT_DOUBLE_EQ(score.precision_at, 0.7);
  EXPECT_DOUBLE_EQ(score.recall_at, 1.0);
  EXPECT_DOUBLE_EQ(score.f_score, 2 * 0.7 / 1.7);
  // Its confidence of 1 reaches the last threshold: every frame is reported at each.
  EXPECT_DOUBLE_EQ(curves.precision.back(), 0.7);
}

TEST(LongTerm, PrecisionIsUndefinedWhereNothingIsReportedAndSequencesAverage) {
  const SequenceTruth truth = leaving_target();
  const std::vector<Box> boxes(11, Box{1, 1, 10, 10});
  const LongTermCurves silent = long_term_curves(truth, boxes, std::vector<double>(11, 0.0));
  EXPECT_TRUE(std::isnan(silent.precision[at(0.5)]));
  EXPECT_DOUBLE_EQ(silent.recall[at(0.5)], 0.0);
  const LongTermCurves sure = long_term_curves(truth, boxes, std::vector<double>(11, 1.0));
  const LongTermScore both = long_term_score({&silent, &sure});
  // At 0.5 only `sure` reports: precision is its own, recall the mean of 1 and 0.
  EXPECT_DOUBLE_EQ(both.precision[at(0.5)], 0.7);
  EXPECT_DOUBLE_EQ(both.recall[at(0.5)], 0.5);
}

TEST(LongTerm, ReacquisitionCountsFramesFromTheReturnToABoxBackOnTheTarget) {
  const SequenceTruth truth = leaving_target();
  std::vector<Box> boxes(11, Box{1, 1, 10, 10});
  boxes[7] = boxes[8] = Box{40, 40, 10, 10};  // still elsewhere for two frames
  std::vector<double> confidence(11, 1.0);
  confidence[9] = 0.2;  // on the target, but not sure of it yet
  const std::vector<Reacquisition> at_half = reacquisitions(truth, boxes, confidence, 0.5);
  ASSERT_EQ(at_half.size(), 1u);
  EXPECT_EQ(at_half[0].returned, 7u);
  EXPECT_EQ(at_half[0].delay, 3u);
  EXPECT_EQ(reacquisitions(truth, boxes, confidence, 0.1)[0].delay, 2u);
  boxes[9] = boxes[10] = Box{40, 40, 10, 10};
  EXPECT_FALSE(reacquisitions(truth, boxes, confidence, 0.1)[0].delay.has_value());
}

}  // namespace
}  // namespace rgbt::eval
