// Fixed-bucket histograms of loop timings: no allocation, constant work per sample, and
// percentiles a summary can quote (1 µs buckets to 1 ms, 10 µs to 10 ms, 100 µs to 1 s). One
// thread adds; any thread may read at any time (relaxed atomics: a reader sees each bucket
// whole, the histogram as it stood within a sample or two).
#pragma once

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>

namespace rgbt::rt {

// The one percentile convention of every figure the rig reports, live or offline: nearest rank,
// the 1-based rank of the smallest of n samples that a share p of them do not exceed.
inline std::uint64_t nearest_rank(double p, std::uint64_t n) {
  const auto rank = static_cast<std::uint64_t>(std::ceil(p * static_cast<double>(n)));
  return std::clamp<std::uint64_t>(rank, 1, std::max<std::uint64_t>(n, 1));
}

// A histogram's buckets as they stood when read: what a reader keeps to subtract from later.
struct HistogramCounts {
  static constexpr std::size_t fine = 1000;    // 0–1 ms by 1 µs
  static constexpr std::size_t medium = 900;   // 1–10 ms by 10 µs
  static constexpr std::size_t coarse = 9900;  // 10 ms–1 s by 100 µs
  static constexpr std::size_t size = fine + medium + coarse + 1;

  std::array<std::uint32_t, size> buckets{};
  std::uint64_t count = 0;
  std::int64_t max_ns = 0;  // of every sample so far, a difference's too

  // The upper edge of the bucket holding the p-quantile, no more than the largest sample, in
  // microseconds; 0 when empty.
  double percentile_us(double p) const {
    if (count == 0) return 0.0;
    const std::uint64_t rank = nearest_rank(p, count);
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b < buckets.size(); ++b) {
      seen += buckets[b];
      if (seen >= rank) return std::min(upper_us(b), static_cast<double>(max_ns) / 1000.0);
    }
    return static_cast<double>(max_ns) / 1000.0;
  }
  // The samples added after `earlier` was read.
  HistogramCounts since(const HistogramCounts& earlier) const {
    HistogramCounts d;
    for (std::size_t b = 0; b < size; ++b) d.buckets[b] = buckets[b] - earlier.buckets[b];
    d.count = count - earlier.count;
    d.max_ns = max_ns;
    return d;
  }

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
};

class LatencyHistogram {
 public:
  // The adding thread only.
  void add(std::int64_t ns) {
    const std::int64_t us = std::max<std::int64_t>(0, ns / 1000);
    std::atomic<std::uint32_t>& bucket = buckets_[HistogramCounts::bucket_of(us)];
    bucket.store(bucket.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    count_.store(count_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    if (ns > max_ns_.load(std::memory_order_relaxed)) max_ns_.store(ns, std::memory_order_relaxed);
  }
  std::uint64_t count() const { return count_.load(std::memory_order_relaxed); }
  std::int64_t max_ns() const { return max_ns_.load(std::memory_order_relaxed); }
  double percentile_us(double p) const { return read().percentile_us(p); }
  HistogramCounts read() const {
    HistogramCounts c;
    for (std::size_t b = 0; b < c.size; ++b) {
      c.buckets[b] = buckets_[b].load(std::memory_order_relaxed);
      c.count += c.buckets[b];  // the buckets' own sum: a rank within them whatever was added since
    }
    c.max_ns = max_ns();
    return c;
  }

 private:
  std::array<std::atomic<std::uint32_t>, HistogramCounts::size> buckets_{};
  std::atomic<std::uint64_t> count_{0};
  std::atomic<std::int64_t> max_ns_{0};
};

}  // namespace rgbt::rt
