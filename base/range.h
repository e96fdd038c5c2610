// The values a number read from a file or a command line may take, and how a refusal of one
// reads: what the configuration, calibration and console readers all check against.
#pragma once

#include <string>

namespace rgbt::base {

// From `min` to `max`, each end included unless marked open, and why the ends are where they are
// (the error says it).
struct Range {
  double min;
  double max;
  const char* why = "";
  bool min_open = false;
  bool max_open = false;

  // False for NaN: no comparison holds for it.
  bool holds(double v) const {
    return (min_open ? v > min : v >= min) && (max_open ? v < max : v <= max);
  }
  // "[2, 32]", "(0, 180)"
  std::string text() const;
  // "VALUE is outside RANGE (WHY)"
  std::string refusal(const std::string& value) const;
};

// What the configuration and the calibration files both bound:
// A camera's (or the simulated rig's) frame: 32 px is the smallest the tracker's patch grid and
// the drift estimator's search fit in; 4096 px the largest the frame pools are sized for (a
// 4096×4096 pair with its slots is already about 400 MB).
inline const Range frame_side_px{32, 4096, "32: the tracker's patch grid; 4096: the frame pools"};

}  // namespace rgbt::base
