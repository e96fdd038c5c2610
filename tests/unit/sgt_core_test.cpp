// SGT on frames rendered in memory, with no image files and no evaluation toolkit: what the
// boards' core build runs under emulation to show the tracker computes there as it does here.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "tests/unit/rendered_scene.h"
#include "tracker/sgt/sgt_tracker.h"

namespace rgbt::sgt {
namespace {

constexpr int width = 320;
constexpr int height = 240;
constexpr double target_w = 40.0;
constexpr double target_h = 60.0;

// The target's box in frame k (1-based x, y as RGBT234 stores boxes): it walks right and a
// little down.
Box target_at(int k) { return {60.0 + 3.0 * k, 80.0 + 0.5 * k, target_w, target_h}; }

FrameSet render(int k) {
  return test::render_scene(target_at(k), static_cast<std::uint64_t>(100 + k), {width, height});
}

double overlap(const Box& a, const Box& b) {
  const double w = std::min(a.x + a.w, b.x + b.w) - std::max(a.x, b.x);
  const double h = std::min(a.y + a.h, b.y + b.h) - std::max(a.y, b.y);
  const double both = std::max(0.0, w) * std::max(0.0, h);
  return both / (a.w * a.h + b.w * b.h - both);
}

std::vector<Box> track(int frames) {
  SgtTracker tracker;
  tracker.init(render(0), target_at(0));
  std::vector<Box> boxes;
  for (int k = 1; k < frames; ++k) boxes.push_back(tracker.update(render(k)).box);
  return boxes;
}

TEST(SgtCore, FollowsATargetRenderedInMemory) {
  const std::vector<Box> boxes = track(30);
  double sum = 0.0;
  for (std::size_t i = 0; i < boxes.size(); ++i)
    sum += overlap(boxes[i], target_at(static_cast<int>(i) + 1));
  EXPECT_GT(sum / static_cast<double>(boxes.size()), 0.6);
  EXPECT_GT(overlap(boxes.back(), target_at(29)), 0.5);
}

TEST(SgtCore, GivesIdenticalBoxesRunToRun) {
  const std::vector<Box> first = track(12);
  const std::vector<Box> second = track(12);
  for (std::size_t i = 0; i < first.size(); ++i) {
    EXPECT_EQ(first[i].x, second[i].x) << "frame " << i + 1;
    EXPECT_EQ(first[i].y, second[i].y) << "frame " << i + 1;
    EXPECT_EQ(first[i].w, second[i].w) << "frame " << i + 1;
  }
}

}  // namespace
}  // namespace rgbt::sgt
