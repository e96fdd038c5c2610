// The loop's side of the live view: a triple buffer of preallocated frame copies. The loop copies
// a cycle's frames into the slot it owns and swaps it with the ready one, never waiting; the
// console's encoder swaps the ready one for its own when it is fresh. Copies are made only while
// someone watches, and no more often than the view's rate, so the view costs the loop at most a
// frame copy per view frame.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>

#include "rig/cycle_topic.h"

namespace rgbt::op {

struct ViewFrame {
  cv::Mat visible;   // BGR8, the CCD's size
  cv::Mat infrared;  // 8-bit on the CCD's grid; an older one when the cycle had none
  rig::CycleRecord record;
};

class ViewFrames final : public rig::CycleSubscriber {
 public:
  // Slots for frames of `width` × `height`; at most one copy per `min_interval_ns` of loop time.
  ViewFrames(int width, int height, std::int64_t min_interval_ns);

  // Loop side: copies a cycle's frames when a view is due and someone watches, else returns at
  // once. A cycle without a fresh CCD frame has nothing to show.
  void on_cycle(const rig::CycleSample& sample) override;

  // Console side.
  void watch(bool watching) { watching_.store(watching, std::memory_order_release); }
  // The newest frames since the last call; nullptr when none is newer. The frame stays valid
  // until the next call.
  const ViewFrame* take();

 private:
  static constexpr int fresh_bit = 4;
  std::array<ViewFrame, 3> slots_;
  int writing_ = 0;            // the loop's slot
  std::atomic<int> ready_{1};  // the slot handed over, with fresh_bit when not yet taken
  int reading_ = 2;            // the console's slot
  std::int64_t min_interval_ns_;
  std::int64_t last_copy_ns_ = 0;
  bool copied_ = false;
  std::atomic<bool> watching_{false};
};

}  // namespace rgbt::op
