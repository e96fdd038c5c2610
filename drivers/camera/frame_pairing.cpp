// Nearest-timestamp pairing over two small rings, deciding each pair as soon as it is certain.
#include "drivers/camera/frame_pairing.h"

#include <cstdlib>

namespace rgbt::drivers {
namespace {

std::int64_t distance(const StampedFrame& a, const StampedFrame& b) {
  return std::llabs(a.timestamp_ns - b.timestamp_ns);
}

}  // namespace

void FramePairer::Queue::push(const StampedFrame& frame) {
  frames[(head + size) % capacity] = frame;
  ++size;
}

void FramePairer::Queue::pop() {
  head = (head + 1) % capacity;
  --size;
}

FramePairer::FramePairer(std::int64_t max_skew_ns) : max_skew_ns_(max_skew_ns) {}

void FramePairer::push(Queue& queue, std::uint64_t& unpaired, const StampedFrame& frame) {
  if (queue.size == capacity) {
    queue.pop();
    ++unpaired;
  }
  queue.push(frame);
}

void FramePairer::push_visible(const StampedFrame& frame) {
  push(visible_, counters_.unpaired_visible, frame);
}

void FramePairer::push_infrared(const StampedFrame& frame) {
  push(infrared_, counters_.unpaired_infrared, frame);
}

std::optional<FramePair> FramePairer::next(bool flush) {
  while (visible_.size > 0 && infrared_.size > 0) {
    const StampedFrame& v = visible_.at(0);
    const StampedFrame& i = infrared_.at(0);
    // A frame older than the other camera's oldest by more than the bound has no partner.
    if (v.timestamp_ns < i.timestamp_ns - max_skew_ns_) {
      visible_.pop();
      ++counters_.unpaired_visible;
      continue;
    }
    if (i.timestamp_ns < v.timestamp_ns - max_skew_ns_) {
      infrared_.pop();
      ++counters_.unpaired_infrared;
      continue;
    }
    // Within the bound: the earlier frame's partner is final unless the later camera's next
    // frame is nearer still, which may be unknown yet.
    const bool visible_first = v.timestamp_ns <= i.timestamp_ns;
    Queue& later = visible_first ? infrared_ : visible_;
    Queue& earlier = visible_first ? visible_ : infrared_;
    std::uint64_t& earlier_unpaired =
        visible_first ? counters_.unpaired_visible : counters_.unpaired_infrared;
    // …and the earlier camera's next frame may suit the later frame better.
    if (earlier.size > 1 &&
        distance(earlier.at(1), later.at(0)) < distance(earlier.at(0), later.at(0))) {
      earlier.pop();
      ++earlier_unpaired;
      continue;
    }
    if (earlier.size < 2 && !flush) return std::nullopt;
    FramePair pair{v, i};
    visible_.pop();
    infrared_.pop();
    ++counters_.pairs;
    return pair;
  }
  return std::nullopt;
}

}  // namespace rgbt::drivers
