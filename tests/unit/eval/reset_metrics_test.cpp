// Accuracy, Robustness and EAO on trajectories small enough to score by hand.
#include "eval/reset_metrics.h"

#include <gtest/gtest.h>

namespace rgbt::eval {
namespace {

using Kind = ResultRow::Kind;

const Box truth_box{1, 1, 10, 10};
const Box half_box{1, 1, 10, 20};  // overlap 100 / 200 with the truth

// 20 frames: init at 0, truth-exact boxes 1..9 (burn-in), half overlaps at 10 and 11, failure
// at 12, skipped 13..16, re-initialised at 17, truth-exact boxes 18 and 19 (burn-in).
std::vector<ResultRow> hand_trajectory() {
  std::vector<ResultRow> rows;
  rows.push_back({Kind::initialised, {}});
  for (int i = 1; i <= 9; ++i) rows.push_back({Kind::box, truth_box});
  rows.push_back({Kind::box, half_box});
  rows.push_back({Kind::box, half_box});
  rows.push_back({Kind::failure, {}});
  for (int i = 13; i <= 16; ++i) rows.push_back({Kind::skipped, {}});
  rows.push_back({Kind::initialised, {}});
  rows.push_back({Kind::box, truth_box});
  rows.push_back({Kind::box, truth_box});
  return rows;
}

const SequenceTruth truth{"hand", {}, std::vector<Box>(20, truth_box), {}};

TEST(ResetMetrics, AccuracySkipsTenFramesFromEachInitialisation) {
  const ResetSequenceScore s = score_trajectory(truth, hand_trajectory());
  EXPECT_EQ(s.accuracy_frames, 2u);  // frames 10 and 11 only
  EXPECT_DOUBLE_EQ(s.accuracy, 0.5);
  EXPECT_EQ(s.failures, 1);
  EXPECT_EQ(s.frames, 20u);
}

TEST(ResetMetrics, SegmentsRunFromEachInitialisationToItsFailureOrTheEnd) {
  const std::vector<Segment> segments = segments_of(truth, hand_trajectory());
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_TRUE(segments[0].failed);
  EXPECT_EQ(segments[0].overlaps.size(), 13u);  // frames 0..12
  EXPECT_DOUBLE_EQ(segments[0].overlaps.back(), 0.0);
  EXPECT_FALSE(segments[1].failed);
  EXPECT_EQ(segments[1].overlaps.size(), 3u);  // frames 17..19
}

TEST(ResetMetrics, ExpectedOverlapPadsFailuresWithZerosAndDropsShortUnfailedSegments) {
  const std::vector<double> curve =
      expected_overlap_curve(segments_of(truth, hand_trajectory()), 20);
  EXPECT_DOUBLE_EQ(curve[0], 1.0);           // both segments: 1
  EXPECT_DOUBLE_EQ(curve[3], 1.0);           // Ns = 4: only the failed segment, four 1s
  EXPECT_DOUBLE_EQ(curve[10], 10.5 / 11.0);  // Ns = 11: 10 × 1 + 0.5
  EXPECT_DOUBLE_EQ(curve[12], 11.0 / 13.0);  // Ns = 13: + 0.5 + 0 (failure)
  EXPECT_DOUBLE_EQ(curve[19], 11.0 / 20.0);  // Ns = 20: padded with zeros
}

TEST(ResetMetrics, IntervalHoldsHalfTheMassAroundTheModalLength) {
  // One length, unit bandwidth: the mode holds 0.399; its left neighbour (0.242) ties the right
  // one and is taken first, bringing the mass to 0.641.
  const EaoInterval one = eao_interval({20});
  EXPECT_EQ(one.low, 19u);
  EXPECT_EQ(one.high, 20u);
  // Lengths spread evenly: the interval is centred on the middle and narrower than the range.
  const EaoInterval spread = eao_interval({100, 150, 150, 200});
  EXPECT_LT(spread.low, 150u);
  EXPECT_GT(spread.high, 150u);
  EXPECT_GT(spread.low, 100u);
  EXPECT_LT(spread.high, 200u);
}

TEST(ResetMetrics, ScoresCombineSequences) {
  const std::vector<ResultRow> rows = hand_trajectory();
  const ResetScore s = score_reset_runs({&truth}, {&rows});
  EXPECT_DOUBLE_EQ(s.accuracy, 0.5);
  EXPECT_DOUBLE_EQ(s.robustness, 1.0);
  EXPECT_DOUBLE_EQ(s.failures_per_100_frames, 5.0);
  EXPECT_NEAR(s.eao, (11.0 / 19.0 + 11.0 / 20.0) / 2.0, 1e-12);
}

}  // namespace
}  // namespace rgbt::eval
