// A small seeded generator (splitmix64): the same numbers on every machine and every run, for
// fault injection and simulation that must replay exactly.
#pragma once

#include <cstdint>

namespace rgbt::rt {

class SeededRandom {
 public:
  explicit SeededRandom(std::uint64_t seed = 1) : state_(seed) {}
  void reseed(std::uint64_t seed) { state_ = seed; }
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // in [0, 1)

 private:
  std::uint64_t state_;
};

}  // namespace rgbt::rt
