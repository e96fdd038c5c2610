// CLOCK_MONOTONIC, the V4L2 timestamp clock, in nanoseconds: reading it and sleeping until it.
#pragma once

#include <cerrno>
#include <cstdint>
#include <ctime>

namespace rgbt::rt {

inline std::int64_t monotonic_ns() {
  timespec now{};
  clock_gettime(CLOCK_MONOTONIC, &now);
  return static_cast<std::int64_t>(now.tv_sec) * 1'000'000'000 + now.tv_nsec;
}

// Sleeps until an absolute time; a signal does not cut it short. A past time returns at once.
inline void sleep_until_ns(std::int64_t at_ns) {
  const timespec at{static_cast<time_t>(at_ns / 1'000'000'000),
                    static_cast<long>(at_ns % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &at, nullptr) == EINTR) {
  }
}

}  // namespace rgbt::rt
