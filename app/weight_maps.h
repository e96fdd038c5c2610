// What SGT trusted, as pictures: a frame's box with its patch weights painted over it, like the
// paper's figure of optimised patch weights.
#pragma once

#include <filesystem>

#include "tracker/tracker.h"

namespace rgbt::app {

// Writes `path` (PNG): the box's pixels from the visible frame (else the infrared one), scaled to
// 128 px on the longer side, under a heat map of the 8 × 8 patch weights (red trusted as target,
// blue suppressed as background), with a scale bar from 0 to 1 beneath.
void write_weight_map(const std::filesystem::path& path, const FrameSet& frames, const Box& box,
                      const PatchWeights& weights);

}  // namespace rgbt::app
