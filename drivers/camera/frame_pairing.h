// Pairs the CCD's and the thermal camera's frames by nearest timestamps within a skew bound,
// whatever their rates, their clocks' drift or a thermal camera's flat-field pause.
#pragma once

#include <array>
#include <cstdint>
#include <optional>

namespace rgbt::drivers {

// What the pairer needs of a frame: when it was exposed and how to find it again.
struct StampedFrame {
  std::int64_t timestamp_ns = 0;
  std::uint64_t sequence = 0;
  int slot = -1;
};

struct FramePair {
  StampedFrame visible;
  StampedFrame infrared;
  std::int64_t skew_ns() const { return infrared.timestamp_ns - visible.timestamp_ns; }
};

struct PairingCounters {
  std::uint64_t pairs = 0;
  std::uint64_t unpaired_visible = 0;
  std::uint64_t unpaired_infrared = 0;
};

class FramePairer {
 public:
  static constexpr std::size_t capacity = 16;  // frames waiting per camera

  explicit FramePairer(std::int64_t max_skew_ns);

  // Frames arrive in timestamp order per camera. When a queue is full its oldest frame is
  // given up as unpaired.
  void push_visible(const StampedFrame& frame);
  void push_infrared(const StampedFrame& frame);

  // The next pair, once it is certain: a frame is paired with the other camera's nearest frame,
  // which is known only when the frame after that one has arrived (or `flush` is set, at the end).
  std::optional<FramePair> next(bool flush = false);

  const PairingCounters& counters() const { return counters_; }

 private:
  struct Queue {
    std::array<StampedFrame, capacity> frames{};
    std::size_t head = 0;
    std::size_t size = 0;
    const StampedFrame& at(std::size_t k) const { return frames[(head + k) % capacity]; }
    void push(const StampedFrame& frame);
    void pop();
  };

  void push(Queue& queue, std::uint64_t& unpaired, const StampedFrame& frame);

  std::int64_t max_skew_ns_;
  Queue visible_;
  Queue infrared_;
  PairingCounters counters_;
};

}  // namespace rgbt::drivers
