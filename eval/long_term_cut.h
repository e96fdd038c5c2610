// Long-term sequences cut out of short-term ones: the target covered by a piece of the same
// frame's background, or a view of 0.4 of the frame each way that follows the target, pans away
// until the target is out of it and comes back, with the truth absent (0,0,0,0) while the target is
// not in view. Both bands are cut alike where a sequence has two.
#pragma once

#include <filesystem>

namespace rgbt::eval {

enum class CutKind { occlusion, exit };

struct LongTermCut {
  CutKind kind = CutKind::occlusion;
  int first = 0;    // 0-based frame at which the target is first hidden
  int frames = 30;  // frames it stays hidden (about a second at 30 Hz)
};

// The view's pan away and back takes this many frames each way.
constexpr int pan_frames = 8;

// Reads the sequence in `source` (RGBT234 layout: visible/ and or infrared/, with visible.txt and
// or infrared.txt) and writes the cut sequence to `out` (new, or empty) in the same layout, with
// init.txt the first band's truth. Throws naming the sequence when the cut does not fit it: frames
// beyond its end, no truth at the first hidden frame, or (exit) no side the target can leave the
// view by on every hidden frame.
void write_long_term_cut(const std::filesystem::path& source, const std::filesystem::path& out,
                         const LongTermCut& cut);

}  // namespace rgbt::eval
