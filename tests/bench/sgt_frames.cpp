// SGT's fixed per-frame workload for counting instructions (scripts/instructions-per-frame.sh):
// renders a short RGB-T scene in memory, tracks it for FRAMES updates after the first frame's
// init, and prints the frames and a checksum of the boxes, which must agree on every ISA.
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string_view>
#include <vector>

#include "tests/unit/tracker/rendered_scene.h"
#include "tracker/sgt/sgt_tracker.h"

namespace {

// The tracker bench's frame size.
const cv::Size frame_size(640, 480);
constexpr int path_frames = 16;

// The target walks right and a little down for path_frames frames, then back, and so on, over one
// background: the scene is rendered once, before init, so however many frames are tracked, the
// start-up work is the same and cancels out of a difference of two counts. Emulated counting is
// slow for start-up instructions too, so the background, the costly part, is rendered only once.
rgbt::Box target_at(int k) { return {200.0 + 3.0 * k, 180.0 + 0.5 * k, 40.0, 60.0}; }

int path_position(int frame) {
  const int period = 2 * (path_frames - 1);
  const int phase = frame % period;
  return phase < path_frames ? phase : period - phase;
}

// FNV-1a over the boxes' bytes: any difference in any bit of any box shows.
std::uint64_t fold(std::uint64_t hash, const rgbt::Box& box) {
  for (const double value : {box.x, box.y, box.w, box.h}) {
    unsigned char bytes[sizeof value];
    std::memcpy(bytes, &value, sizeof value);
    for (const unsigned char byte : bytes) hash = (hash ^ byte) * 0x100000001b3ULL;
  }
  return hash;
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 0;
  const std::string_view arg = argc == 2 ? argv[1] : "";
  const auto [end, error] = std::from_chars(arg.data(), arg.data() + arg.size(), frames);
  if (arg.empty() || error != std::errc() || end != arg.data() + arg.size() || frames < 0) {
    std::fprintf(stderr, "usage: rgbt_sgt_frames FRAMES   (updates after the first frame)\n");
    return 2;
  }
  const rgbt::FrameSet background = rgbt::test::render_background(1, frame_size);
  std::vector<rgbt::FrameSet> scene;
  for (int k = 0; k < path_frames; ++k) {
    scene.push_back({background.visible.clone(), background.infrared.clone()});
    rgbt::test::draw_target(scene.back(), target_at(k));
  }

  rgbt::sgt::SgtTracker tracker;
  tracker.init(scene[0], target_at(0));
  std::uint64_t checksum = 0xcbf29ce484222325ULL;
  rgbt::Box box = target_at(0);
  for (int frame = 1; frame <= frames; ++frame) {
    box = tracker.update(scene[static_cast<std::size_t>(path_position(frame))]).box;
    checksum = fold(checksum, box);
  }
  // The true box beside the last one: a tracker that lost the target would do other work.
  const rgbt::Box truth = target_at(path_position(frames));
  std::printf("frames %d checksum %016llx last %.2f %.2f %.2f %.2f truth %.2f %.2f %.2f %.2f\n",
              frames, static_cast<unsigned long long>(checksum), box.x, box.y, box.w, box.h,
              truth.x, truth.y, truth.w, truth.h);
  return 0;
}
