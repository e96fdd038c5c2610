// Stage one's boxes between keyframes: SGT run forward and backward from the neighbouring
// keyframes and smoothed into one track, or plain interpolation (docs/annotation.md).
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "tracker/tracker.h"

namespace rgbt::op {

// The pair at a 0-based frame index of the sequence being annotated.
using FrameSource = std::function<FrameSet(std::size_t)>;

// Boxes strictly between keyframes `first` and `last` (0-based indices into `boxes`) set on the
// straight line between the two keyframes' boxes: exact on straight motion at constant speed.
void interpolate_between(std::vector<Box>& boxes, std::size_t first, std::size_t last);

// Boxes strictly between keyframes `first` and `last` from `tracker` started on each keyframe and
// run towards the other: the smoothest track near both runs' boxes, each run weighed most near the
// keyframe it started from (its drift has had the fewest frames to grow) and a box far off the
// track weighed down, so where one run lost the target the other carries the fill.
void track_between(std::vector<Box>& boxes, std::size_t first, std::size_t last,
                   const FrameSource& frames, const std::string& tracker);

}  // namespace rgbt::op
