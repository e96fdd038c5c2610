// Each scoring convention of the toolkits, checked on boxes small enough to work out by hand.
#include "eval/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace rgbt::eval {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

SequenceTruth truth_of(std::vector<Box> visible, std::vector<Box> infrared = {}) {
  return SequenceTruth{"s", {}, std::move(visible), std::move(infrared)};
}

TEST(Overlap, CountsPixelsInclusively) {
  EXPECT_DOUBLE_EQ(overlap({1, 1, 10, 10}, {1, 1, 10, 10}), 1.0);
  // Touching edges share no pixel: columns 1..10 and 11..20.
  EXPECT_DOUBLE_EQ(overlap({1, 1, 10, 10}, {11, 1, 10, 10}), 0.0);
  // One shared column of 10 pixels: 10 / (100 + 100 - 10).
  EXPECT_DOUBLE_EQ(overlap({1, 1, 10, 10}, {10, 1, 10, 10}), 10.0 / 190.0);
  // Half-pixel offsets keep the inclusive +1: width min(10.5,15.5)-max(1.5,6.5)+1 = 5.
  EXPECT_DOUBLE_EQ(overlap({1.5, 1, 10, 10}, {6.5, 1, 10, 10}), 50.0 / 150.0);
}

TEST(Overlap, IsNaNForANonFiniteBox) {
  EXPECT_TRUE(std::isnan(overlap({nan, 1, 10, 10}, {1, 1, 10, 10})));
}

TEST(MeasureFrames, TakesTheCentreAtXPlusHalfTheWidth) {
  // Centres (1 + 5, 1 + 5) and (4 + 5, 5 + 5): a 3-4-5 triangle.
  const FrameMeasures m =
      measure_frames(Protocol::rgbt234, truth_of({{1, 1, 10, 10}}), {{4, 5, 10, 10}});
  EXPECT_DOUBLE_EQ(m.centre_error[0], 5.0);
}

TEST(MeasureFrames, LasherTakesTheCentreAtXPlusHalfOfWidthLessOne) {
  // Result centre 1 + 9/2 = 5.5 vs truth 1 + 19/2 = 10.5 in x; y equal.
  const FrameMeasures m =
      measure_frames(Protocol::lasher, truth_of({{1, 1, 10, 10}, {1, 1, 20, 10}}),
                     {{1, 1, 10, 10}, {1, 1, 10, 10}});
  EXPECT_DOUBLE_EQ(m.centre_error[1], 5.0);
}

TEST(MeasureFrames, UsesTheNearestModalityForErrorAndTheBestForOverlap) {
  const SequenceTruth truth = truth_of({{1, 1, 10, 10}}, {{21, 1, 10, 10}});
  const FrameMeasures m = measure_frames(Protocol::rgbt234, truth, {{18, 1, 10, 10}});
  EXPECT_DOUBLE_EQ(m.centre_error[0], 3.0);      // min(17, 3)
  EXPECT_DOUBLE_EQ(m.overlap[0], 70.0 / 130.0);  // max(0, 70 / 130)
}

TEST(MeasureFrames, AModalityWithoutARowTakesTheOther) {
  // kite2: one infrared row fewer than visible rows.
  const SequenceTruth truth = truth_of({{1, 1, 10, 10}, {1, 1, 10, 10}}, {{50, 50, 10, 10}});
  const FrameMeasures m =
      measure_frames(Protocol::rgbt234, truth, {{1, 1, 10, 10}, {1, 1, 10, 10}});
  ASSERT_EQ(m.overlap.size(), 2u);
  EXPECT_DOUBLE_EQ(m.overlap[1], 1.0);
  EXPECT_DOUBLE_EQ(m.centre_error[1], 0.0);
}

TEST(MeasureFrames, ANaNResultIsAMissAtEveryThreshold) {
  const FrameMeasures m =
      measure_frames(Protocol::rgbt234, truth_of({{1, 1, 10, 10}}), {{nan, nan, nan, nan}});
  const SequenceCurves c = count_hits(Protocol::rgbt234, m);
  EXPECT_EQ(c.precision_hits.back(), 0.0);
  EXPECT_EQ(c.success_hits.front(), 0.0);
}

TEST(MeasureFrames, ScoresTheShorterOfResultsAndTruth) {
  const SequenceTruth truth = truth_of({{1, 1, 10, 10}, {1, 1, 10, 10}, {1, 1, 10, 10}});
  EXPECT_EQ(
      measure_frames(Protocol::rgbt234, truth, {{1, 1, 10, 10}, {1, 1, 10, 10}}).overlap.size(),
      2u);
  EXPECT_EQ(measure_frames(Protocol::rgbt234, truth, std::vector<Box>(5, Box{1, 1, 10, 10}))
                .overlap.size(),
            3u);
}

TEST(Thresholds, Rgbt234CountsAnErrorOfExactly20AsAHit) {
  const FrameMeasures m =
      measure_frames(Protocol::rgbt234, truth_of({{1, 1, 10, 10}}), {{21, 1, 10, 10}});
  EXPECT_DOUBLE_EQ(score_sequence(Protocol::rgbt234, count_hits(Protocol::rgbt234, m)).pr, 1.0);
}

TEST(Thresholds, GtotCountsAnErrorOfExactly5AsAMiss) {
  const SequenceTruth truth = truth_of({{1, 1, 10, 10}, {1, 1, 10, 10}});
  const FrameMeasures m = measure_frames(Protocol::gtot, truth, {{6, 1, 10, 10}, {5, 1, 10, 10}});
  EXPECT_DOUBLE_EQ(score_sequence(Protocol::gtot, count_hits(Protocol::gtot, m)).pr, 0.5);
}

TEST(Thresholds, SuccessCountsOverlapStrictlyAboveTheThreshold) {
  // Overlap exactly 0.5 is a hit for thresholds 0 .. 0.45 only: 10 of 21 points.
  const FrameMeasures m =
      measure_frames(Protocol::rgbt234, truth_of({{1, 1, 10, 10}}), {{1, 1, 10, 20}});
  ASSERT_DOUBLE_EQ(m.overlap[0], 0.5);
  EXPECT_DOUBLE_EQ(score_sequence(Protocol::rgbt234, count_hits(Protocol::rgbt234, m)).sr,
                   10.0 / 21.0);
}

TEST(Thresholds, GtotSuccessIsTheTrapezoidAreaOnFiftyOneThresholds) {
  // All overlaps 1: success 1 at every threshold below 1 and 0 at 1, area 1 - 0.02 / 2.
  const FrameMeasures m =
      measure_frames(Protocol::gtot, truth_of({{1, 1, 10, 10}}), {{1, 1, 10, 10}});
  EXPECT_NEAR(score_sequence(Protocol::gtot, count_hits(Protocol::gtot, m)).sr, 0.99, 1e-12);
}

TEST(Averaging, Rgbt234AveragesSequencesGtotPoolsFrames) {
  // Sequence a: 1 frame, a hit. Sequence b: 3 frames, all misses.
  const SequenceTruth a = truth_of({{1, 1, 10, 10}});
  const SequenceTruth b = truth_of(std::vector<Box>(3, Box{1, 1, 10, 10}));
  const std::vector<Box> far(3, Box{100, 100, 10, 10});
  for (const Protocol p : {Protocol::rgbt234, Protocol::gtot}) {
    const SequenceCurves ca = count_hits(p, measure_frames(p, a, {{1, 1, 10, 10}}));
    const SequenceCurves cb = count_hits(p, measure_frames(p, b, far));
    const Score s = score_sequences(p, {&ca, &cb});
    EXPECT_DOUBLE_EQ(s.pr, p == Protocol::gtot ? 0.25 : 0.5) << to_string(p);
    EXPECT_EQ(s.frames, 4u);
  }
}

TEST(Lasher, ReplacesFrameOneWithTheTruthAndHoldsTheLastBoxOverBadRows) {
  const SequenceTruth truth = truth_of(std::vector<Box>(4, Box{1, 1, 10, 10}));
  const std::vector<Box> results = {
      {90, 90, 10, 10}, {1, 1, 10, 10}, {nan, nan, nan, nan}, {5, 5, 0, 10}};
  const FrameMeasures m = measure_frames(Protocol::lasher, truth, results);
  for (const double o : m.overlap) EXPECT_DOUBLE_EQ(o, 1.0);
}

TEST(Lasher, AnAbsentTargetIsAPrecisionHitAndASuccessMissInTheDenominator) {
  const SequenceTruth truth = truth_of({{1, 1, 10, 10}, absent_target()});
  const FrameMeasures m =
      measure_frames(Protocol::lasher, truth, {{1, 1, 10, 10}, {50, 50, 10, 10}});
  const Score s = score_sequence(Protocol::lasher, count_hits(Protocol::lasher, m));
  EXPECT_DOUBLE_EQ(s.pr, 1.0);
  EXPECT_DOUBLE_EQ(s.npr, 1.0);
  EXPECT_DOUBLE_EQ(s.curves.success[0], 0.5);
}

TEST(Lasher, NormalisedPrecisionDividesOffsetsByTheTruthSize) {
  // dx = 2 on a 10-wide box, dy = 0: normalised error 0.2, a hit at 0.2, a miss at 0.19.
  const FrameMeasures m =
      measure_frames(Protocol::lasher, truth_of({{1, 1, 10, 10}, {1, 1, 10, 10}}),
                     {{1, 1, 10, 10}, {3, 1, 10, 10}});
  EXPECT_NEAR(m.normalized_error[1], 0.2, 1e-12);
}

}  // namespace
}  // namespace rgbt::eval
