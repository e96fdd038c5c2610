// The RGB-T scene SGT's board test and its per-frame workload track: rendered in memory, because
// the boards' core build reads no image files.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>

#include "tracker/tracker.h"

namespace rgbt::test {

// A striped, coloured target in `target` (1-based x, y as RGBT234 stores boxes) on a noisy
// checkerboard in the CCD; warm on a cooler, banded background in the thermal band. The target
// lies inside the image. The same arguments give the same bytes on every machine.
FrameSet render_scene(const Box& target, std::uint64_t noise_seed, cv::Size size);

// The two steps of render_scene, for a caller that moves one target over one background: drawing
// the target is cheap, rendering the background is not.
FrameSet render_background(std::uint64_t noise_seed, cv::Size size);
void draw_target(FrameSet& frames, const Box& target);

}  // namespace rgbt::test
