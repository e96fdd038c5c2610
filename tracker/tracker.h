// The interface every tracker of the rig implements, for RGB-T, RGB-only and thermal-only input.
#pragma once

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "tracker/box.h"

namespace rgbt {

// One instant's images, already in the RGB camera's coordinates. A modality the input lacks is an
// empty Mat. Visible is 8-bit BGR; infrared is 8-bit grey.
struct FrameSet {
  cv::Mat visible;
  cv::Mat infrared;
};

struct Modalities {
  bool visible = false;
  bool infrared = false;
};

// The paper's patch grid: a box is cut into 8 × 8 patches, row by row.
inline constexpr int weight_grid_side = 8;
using PatchWeights = std::array<float, weight_grid_side * weight_grid_side>;

// What a tracker that learns to weigh its input trusted for a frame's box: each
// band's weight in its descriptor (visible, infrared; 0 for a band it does not see) and the
// box's patch weights (1 trusted as target, lower suppressed as background).
struct LearnedWeights {
  std::array<double, 2> modalities{};
  PatchWeights patches{};
};

// Whether the box is on the target, as the tracker judges it over its last frames: tracking
// (learn, follow), uncertain (do not learn, do not follow), lost (searching for it).
enum class TrackState : std::uint8_t { tracking, uncertain, lost };

struct TrackResult {
  Box box;
  // How likely it is that the box is on the target, in [0, 1]: 0 for "not there".
  double confidence = 0.0;
  TrackState state = TrackState::lost;
};

class Tracker {
 public:
  virtual ~Tracker() = default;

  // The modalities the tracker reads; a fusion tracker runs on whichever of its inputs exist.
  virtual Modalities uses() const = 0;
  virtual void init(const FrameSet& frames, const Box& target) = 0;
  virtual TrackResult update(const FrameSet& frames) = 0;
  // The weights behind the last box reported (by init or update); none from a tracker that does
  // not learn any.
  virtual std::optional<LearnedWeights> learned_weights() const { return std::nullopt; }
};

}  // namespace rgbt
