// Makes a short RGB-T benchmark sequence with known ground truth, written in the RGBT234 layout.
#pragma once

#include <cstdint>
#include <filesystem>

#include "tracker/box.h"

namespace rgbt::eval {

struct SyntheticSequenceSpec {
  int frames = 120;
  int width = 320;
  int height = 240;
  std::uint32_t seed = 1;  // varies the scene and the noise; the path follows from size and length
  // The thermal camera's residual misalignment: the target sits this much further right/down
  // in the infrared image than in the visible one (whole pixels).
  int infrared_dx = 2;
  int infrared_dy = 1;
  // The target's size is multiplied by this every frame on top of the gentle swing: > 1 zooms
  // in (or the target approaches), < 1 zooms out. 1 leaves the swing alone.
  double zoom = 1.0;
};

// Writes DIR/visible/00001v.png…, DIR/infrared/00001i.png…, visible.txt, infrared.txt and
// init.txt (1-based x,y,w,h per frame). The scene: a textured, cluttered background; a target
// that moves on a smooth path, changes scale a little (times spec.zoom per frame), and is warm in
// the thermal band; the visible image darkens over the middle third (low illumination) and a cool
// occluder crosses the target for a few frames. Same spec, same bytes.
void write_synthetic_sequence(const std::filesystem::path& directory,
                              const SyntheticSequenceSpec& spec);

}  // namespace rgbt::eval
