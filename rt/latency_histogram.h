// Fixed-bucket histograms of loop timings: no allocation, constant work per sample, and
// percentiles a summary can quote (1 µs buckets to 1 ms, 10 µs to 10 ms, 100 µs to 1 s).
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>

namespace rgbt::rt {

class LatencyHistogram {
 public:
  void add(std::int64_t ns) {
    const std::int64_t us = std::max<std::int64_t>(0, ns / 1000);
    ++buckets_[bucket_of(us)];
    ++count_;
    max_ns_ = std::max(max_ns_, ns);
  }
  std::uint64_t count() const { return count_; }
  std::int64_t max_ns() const { return max_ns_; }
  // The upper edge of the bucket holding the p-quantile, in microseconds; 0 when empty.
  double percentile_us(double p) const {
    if (count_ == 0) return 0.0;
    const auto rank = static_cast<std::uint64_t>(p * static_cast<double>(count_ - 1)) + 1;
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b < buckets_.size(); ++b) {
      seen += buckets_[b];
      if (seen >= rank) return std::min(upper_us(b), static_cast<double>(max_ns_) / 1000.0);
    }
    return static_cast<double>(max_ns_) / 1000.0;
  }

 private:
  static constexpr std::size_t fine = 1000;    // 0–1 ms by 1 µs
  static constexpr std::size_t medium = 900;   // 1–10 ms by 10 µs
  static constexpr std::size_t coarse = 9900;  // 10 ms–1 s by 100 µs
  static std::size_t bucket_of(std::int64_t us) {
    if (us < 1000) return static_cast<std::size_t>(us);
    if (us < 10'000) return fine + static_cast<std::size_t>((us - 1000) / 10);
    if (us < 1'000'000) return fine + medium + static_cast<std::size_t>((us - 10'000) / 100);
    return fine + medium + coarse;  // a second or more
  }
  static double upper_us(std::size_t b) {
    if (b < fine) return static_cast<double>(b + 1);
    if (b < fine + medium) return 1000.0 + 10.0 * static_cast<double>(b - fine + 1);
    if (b < fine + medium + coarse)
      return 10'000.0 + 100.0 * static_cast<double>(b - fine - medium + 1);
    return 1e12;
  }

  std::array<std::uint32_t, fine + medium + coarse + 1> buckets_{};
  std::uint64_t count_ = 0;
  std::int64_t max_ns_ = 0;
};

}  // namespace rgbt::rt
