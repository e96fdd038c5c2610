// The clock seam: CLOCK_MONOTONIC for the live rig, a virtual clock for replay and tests.
#pragma once

#include <atomic>
#include <cstdint>

#include "rt/monotonic_clock.h"

namespace rgbt::rt {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual std::int64_t now_ns() const = 0;
  // Returns at `at_ns` or later; a time already past returns at once.
  virtual void sleep_until_ns(std::int64_t at_ns) = 0;
};

class MonotonicClock final : public Clock {
 public:
  std::int64_t now_ns() const override { return monotonic_ns(); }
  void sleep_until_ns(std::int64_t at_ns) override { rt::sleep_until_ns(at_ns); }
};

// The process's one CLOCK_MONOTONIC, for code given no other clock.
inline Clock& monotonic_clock() {
  static MonotonicClock clock;
  return clock;
}

// Time that moves only when someone sleeps on it or advances it: a replay runs as fast as the
// machine allows and two runs see the same timestamps.
class VirtualClock final : public Clock {
 public:
  explicit VirtualClock(std::int64_t start_ns = 0) : now_(start_ns) {}
  std::int64_t now_ns() const override { return now_.load(std::memory_order_acquire); }
  void sleep_until_ns(std::int64_t at_ns) override {
    std::int64_t now = now_.load(std::memory_order_acquire);
    while (at_ns > now && !now_.compare_exchange_weak(now, at_ns, std::memory_order_acq_rel)) {
    }
  }
  void advance_ns(std::int64_t by_ns) { now_.fetch_add(by_ns, std::memory_order_acq_rel); }

 private:
  std::atomic<std::int64_t> now_;
};

}  // namespace rgbt::rt
