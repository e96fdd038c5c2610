// The tracking, uncertain and lost states from a per-frame confidence, with hysteresis, and the
// states of trackers that report only success or failure.
#pragma once

#include <optional>
#include <string_view>

#include "tracker/tracker.h"

namespace rgbt {

// "tracking", "uncertain" or "lost": the word every output of the rig uses.
constexpr const char* track_state_name(TrackState state) {
  switch (state) {
    case TrackState::tracking:
      return "tracking";
    case TrackState::uncertain:
      return "uncertain";
    case TrackState::lost:
      break;
  }
  return "lost";
}

// The state a word names, as track_state_name() writes it; none for any other word.
constexpr std::optional<TrackState> track_state_from_name(std::string_view name) {
  for (const TrackState s : {TrackState::tracking, TrackState::uncertain, TrackState::lost})
    if (name == track_state_name(s)) return s;
  return std::nullopt;
}

// Where a confidence moves the state. The state leaves tracking only after `frames_to_doubt`
// frames in a row below `doubt`, turns lost after `frames_to_lose` below `lose` or
// `frames_untrusted_to_lose` below `trust` (a target long in doubt is as good as lost), and comes
// back to tracking after `frames_to_trust` in a row at or above `trust` (above `doubt`: a
// confidence that wavers at the threshold does not flip the state every frame), or from lost at or
// above `reacquire` (a lost target is taken back only on stronger evidence than a doubted one is
// kept on, or the background the box was left on is taken for it).
struct TrackStateRule {
  double doubt = 0.5;
  double lose = 0.25;
  double trust = 0.6;
  double reacquire = 0.8;
  int frames_to_doubt = 2;
  int frames_to_lose = 3;
  int frames_to_trust = 2;
  int frames_untrusted_to_lose = 15;
};

class TrackStateFilter {
 public:
  explicit TrackStateFilter(const TrackStateRule& rule = {}) : rule_(rule) {}

  // The first frame, whose box is given: tracking.
  void reset() { *this = TrackStateFilter(rule_); }

  TrackState next(double confidence) {
    below_doubt_ = confidence < rule_.doubt ? below_doubt_ + 1 : 0;
    below_lose_ = confidence < rule_.lose ? below_lose_ + 1 : 0;
    const double return_line = state_ == TrackState::lost ? rule_.reacquire : rule_.trust;
    above_trust_ = confidence >= return_line ? above_trust_ + 1 : 0;
    below_trust_ = confidence < rule_.trust ? below_trust_ + 1 : 0;
    if (below_lose_ >= rule_.frames_to_lose || below_trust_ >= rule_.frames_untrusted_to_lose) {
      state_ = TrackState::lost;
    } else if (state_ == TrackState::tracking && below_doubt_ >= rule_.frames_to_doubt) {
      state_ = TrackState::uncertain;
    } else if (state_ != TrackState::tracking && above_trust_ >= rule_.frames_to_trust) {
      state_ = TrackState::tracking;
    }
    return state_;
  }

  TrackState state() const { return state_; }

 private:
  TrackStateRule rule_;
  TrackState state_ = TrackState::tracking;
  int below_doubt_ = 0;
  int below_lose_ = 0;
  int above_trust_ = 0;
  int below_trust_ = 0;
};

// A tracker that reports only whether it succeeded: all its parts (1), some (uncertain), none
// (0, lost).
constexpr TrackState state_of_success_share(double share) {
  if (share >= 1.0) return TrackState::tracking;
  return share > 0.0 ? TrackState::uncertain : TrackState::lost;
}

}  // namespace rgbt
