// Fills the frames between two keyframes, by the tracker both ways or by interpolation.
#include "app/annotation/keyframe_fill.h"

#include <stdexcept>

#include "tracker/registry.h"

namespace rgbt::app {
namespace {

// (a·(n−k) + b·k) / n: exact in doubles for whole-pixel boxes, where a + (b − a)·k/n rounds.
Box blend(const Box& a, const Box& b, std::size_t k, std::size_t n) {
  const double wa = static_cast<double>(n - k);
  const double wb = static_cast<double>(k);
  const double total = static_cast<double>(n);
  return Box{(a.x * wa + b.x * wb) / total, (a.y * wa + b.y * wb) / total,
             (a.w * wa + b.w * wb) / total, (a.h * wa + b.h * wb) / total};
}

void check_keyframes(const std::vector<Box>& boxes, std::size_t first, std::size_t last) {
  if (last >= boxes.size())
    throw std::invalid_argument("keyframe " + std::to_string(last + 1) +
                                " is past the last frame " + std::to_string(boxes.size()));
  if (last <= first)
    throw std::invalid_argument("keyframe " + std::to_string(last + 1) + " is not after keyframe " +
                                std::to_string(first + 1));
  for (const std::size_t k : {first, last}) {
    if (!is_valid(boxes[k]))
      throw std::invalid_argument("keyframe " + std::to_string(k + 1) + " has no box");
  }
}

// The tracker's boxes for frames from..to (inclusive, either direction), started on `from`.
std::vector<Box> run(const std::string& name, const FrameSource& frames, const Box& start,
                     std::size_t from, std::size_t to) {
  const std::unique_ptr<Tracker> tracker = make_tracker(name);
  tracker->init(frames(from), start);
  std::vector<Box> boxes{start};
  const bool forward = to > from;
  for (std::size_t k = from; k != to;) {
    k = forward ? k + 1 : k - 1;
    boxes.push_back(tracker->update(frames(k)).box);
  }
  return boxes;
}

}  // namespace

void interpolate_between(std::vector<Box>& boxes, std::size_t first, std::size_t last) {
  check_keyframes(boxes, first, last);
  const std::size_t n = last - first;
  for (std::size_t k = 1; k < n; ++k) boxes[first + k] = blend(boxes[first], boxes[last], k, n);
}

void track_between(std::vector<Box>& boxes, std::size_t first, std::size_t last,
                   const FrameSource& frames, const std::string& tracker) {
  check_keyframes(boxes, first, last);
  const std::size_t n = last - first;
  const std::vector<Box> forward = run(tracker, frames, boxes[first], first, last);
  const std::vector<Box> backward = run(tracker, frames, boxes[last], last, first);
  for (std::size_t k = 1; k < n; ++k) boxes[first + k] = blend(forward[k], backward[n - k], k, n);
}

}  // namespace rgbt::app
