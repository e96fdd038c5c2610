// The tracking, uncertain and lost states: each change needs its run of frames, and no flicker.
#include "tracker/track_state.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace rgbt {
namespace {

// The states' first letters for a run of confidences under the default rule.
std::string states_of(const std::vector<double>& confidences) {
  TrackStateFilter filter;
  std::string letters;
  for (const double c : confidences) letters += track_state_name(filter.next(c))[0];
  return letters;
}

TEST(TrackState, OneLowFrameIsNoDoubtTwoAre) {
  EXPECT_EQ(states_of({0.9, 0.4, 0.9, 0.4, 0.4, 0.9}), "ttttuu");
}

TEST(TrackState, LostNeedsThreeFramesBelowTheLossLine) {
  EXPECT_EQ(states_of({0.1, 0.1, 0.1, 0.1}), "tull");
}

TEST(TrackState, ALostTargetComesBackOnlyAboveTheReacquisitionLineAndAfterTwoFrames) {
  // 0.7 is above `trust` (0.6) but below `reacquire` (0.8): it does not take a lost target back.
  EXPECT_EQ(states_of({0.1, 0.1, 0.1, 0.7, 0.7, 0.7, 0.85, 0.85}), "tulllllt");
}

TEST(TrackState, UncertainComesBackAboveTheTrustLineWithoutPassingLost) {
  // 0.55 is above `doubt` (0.5) but below `trust` (0.6): it does not bring tracking back.
  EXPECT_EQ(states_of({0.4, 0.4, 0.55, 0.55, 0.7, 0.7}), "tuuuut");
}

TEST(TrackState, SuccessSharesMapToStates) {
  EXPECT_EQ(state_of_success_share(1.0), TrackState::tracking);
  EXPECT_EQ(state_of_success_share(0.5), TrackState::uncertain);
  EXPECT_EQ(state_of_success_share(0.0), TrackState::lost);
}

}  // namespace
}  // namespace rgbt
