// SGT on frames rendered in memory, with no image files and no evaluation toolkit: what the
// boards' core build runs under emulation to show the tracker computes there as it does here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "tests/unit/tracker/rendered_scene.h"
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
    sum += area_overlap(boxes[i], target_at(static_cast<int>(i) + 1));
  EXPECT_GT(sum / static_cast<double>(boxes.size()), 0.6);
  EXPECT_GT(area_overlap(boxes.back(), target_at(29)), 0.5);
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

// A target that moves 30 px a frame, 1.2 times the search window's half side (√(wh) = 24.5 px):
// centred on the last position the window never holds it; half the last displacement ahead, it
// does (SgtParams::motion_prediction).
TEST(SgtCore, KeepsATargetThatMovesFurtherThanItsWindowEachFrame) {
  constexpr int frames = 18;
  const auto fast_at = [](int k) { return Box{40.0 + 30.0 * k, 100.0 + 2.0 * k, 20.0, 30.0}; };
  const auto render_fast = [&](int k) {
    return test::render_scene(fast_at(k), static_cast<std::uint64_t>(200 + k), {640, height});
  };
  SgtTracker tracker;
  tracker.init(render_fast(0), fast_at(0));
  double sum = 0.0;
  for (int k = 1; k < frames; ++k)
    sum += area_overlap(tracker.update(render_fast(k)).box, fast_at(k));
  EXPECT_GT(sum / (frames - 1), 0.6);
}

// A target that grows (zoom > 1) or shrinks by a known factor per frame about a fixed centre,
// its stripes scaled with it so that it looks the same at every size, only nearer.
Box zoomed_at(int k, double zoom) {
  const double w = 36.0 * std::pow(zoom, k);
  const double h = 54.0 * std::pow(zoom, k);
  return {160.0 + 0.5 * k - w / 2.0, 120.0 - h / 2.0, w, h};
}

FrameSet render_zoomed(int k, double zoom) {
  FrameSet f = test::render_background(static_cast<std::uint64_t>(300 + k), {width, height});
  const Box b = zoomed_at(k, zoom);
  const int x0 = static_cast<int>(std::lround(b.x - 1.0));
  const int y0 = static_cast<int>(std::lround(b.y - 1.0));
  const int x1 = static_cast<int>(std::lround(b.x - 1.0 + b.w));
  const int y1 = static_cast<int>(std::lround(b.y - 1.0 + b.h));
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const bool stripe = static_cast<int>(10.0 * (y - y0) / (y1 - y0)) % 2 == 0;
      const bool core = std::abs(x - (x0 + x1) / 2.0) < (x1 - x0) / 6.0;
      f.visible.at<cv::Vec3b>(y, x) = core     ? cv::Vec3b(40, 200, 60)
                                      : stripe ? cv::Vec3b(30, 40, 200)
                                               : cv::Vec3b(220, 200, 40);
      f.infrared.at<std::uint8_t>(y, x) = static_cast<std::uint8_t>(stripe ? 200 : 180);
    }
  return f;
}

// SGT's box follows a steady zoom: 1.5%/frame over 40 frames is 1.79× (or 0.56×), and the box
// ends within 10% of it. The paper's pyramid (`sgt-pyramid`: 5 sizes 3% apart scored by the SVM,
// at a cost of 0.02 a step) lags: its box ends at 0.73× the growing target and fails this.
void expect_size_follows(double zoom) {
  constexpr int frames = 40;
  SgtTracker tracker;
  tracker.init(render_zoomed(0, zoom), zoomed_at(0, zoom));
  Box box;
  for (int k = 1; k < frames; ++k) box = tracker.update(render_zoomed(k, zoom)).box;
  const Box truth = zoomed_at(frames - 1, zoom);
  const double ratio = std::sqrt(box.w * box.h / (truth.w * truth.h));
  EXPECT_NEAR(ratio, 1.0, 0.10) << "zoom " << zoom << ": box " << box.w << "x" << box.h
                                << ", target " << truth.w << "x" << truth.h;
  EXPECT_GT(area_overlap(box, truth), 0.6) << "zoom " << zoom;
}

TEST(SgtCore, ItsBoxFollowsAGrowingTarget) { expect_size_follows(1.015); }

TEST(SgtCore, ItsBoxFollowsAShrinkingTarget) { expect_size_follows(1.0 / 1.015); }

// A target that keeps its size keeps the box's: the filter does not creep.
TEST(SgtCore, ItsBoxKeepsTheSizeOfATargetThatKeepsItsOwn) { expect_size_follows(1.0); }

}  // namespace
}  // namespace rgbt::sgt
