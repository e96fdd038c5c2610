// The interface every tracker of the rig implements, for RGB-T, RGB-only and thermal-only input.
#pragma once

#include <opencv2/core.hpp>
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

struct TrackResult {
  Box box;
  double confidence = 0.0;  // 0 when the tracker reports it lost the target
};

class Tracker {
 public:
  virtual ~Tracker() = default;

  // The modalities the tracker reads; a fusion tracker runs on whichever of its inputs exist.
  virtual Modalities uses() const = 0;
  virtual void init(const FrameSet& frames, const Box& target) = 0;
  virtual TrackResult update(const FrameSet& frames) = 0;
};

}  // namespace rgbt
