// The rig's frame pairer on two free-running streams: in step at equal rates, the nearest frame
// across rates and through a thermal pause, and a CCD frame never paired twice.
#include "rig/frame_pairing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <deque>
#include <vector>

namespace rgbt::rig {
namespace {

constexpr std::int64_t ms = 1'000'000;

struct Stamp {
  std::int64_t timestamp_ns = 0;
  std::uint64_t sequence = 0;
};

struct Stream {
  double fps;
  double offset_ms = 0.0;
  std::int64_t at(std::uint64_t k) const {
    return std::llround((offset_ms + 1000.0 * static_cast<double>(k) / fps) * ms);
  }
};

// A camera as the loop sees it: the frames exposed by `now`, the newest two kept.
class Camera {
 public:
  Camera(Stream stream, double pause_from_s = -1, double pause_to_s = -1)
      : stream_(stream), pause_from_ns_(pause_from_s * 1e9), pause_to_ns_(pause_to_s * 1e9) {}

  NewestTwo<Stamp> at(std::int64_t now) {
    for (; stream_.at(next_) <= now; ++next_) {
      const auto t = static_cast<double>(stream_.at(next_));
      if (t >= pause_from_ns_ && t < pause_to_ns_) continue;  // a flat-field pause: none come
      kept_.push_back({stream_.at(next_), next_});
      if (kept_.size() > 2) kept_.pop_front();
    }
    if (kept_.empty()) return {};
    return {&kept_.back(), kept_.size() == 2 ? &kept_.front() : nullptr};
  }

 private:
  Stream stream_;
  double pause_from_ns_;
  double pause_to_ns_;
  std::uint64_t next_ = 0;
  std::deque<Stamp> kept_;
};

struct Paired {
  std::int64_t cycle_ns;
  Stamp visible;
  Stamp infrared;
  std::int64_t apart_ns() const { return std::abs(visible.timestamp_ns - infrared.timestamp_ns); }
};

// A loop at the CCD's rate, `phase_ms` after each CCD exposure, pairing as the rig does.
std::vector<Paired> run(Camera ccd, Camera thermal, double ccd_fps, double phase_ms, int cycles) {
  std::vector<Paired> pairs;
  std::uint64_t paired_ccd = ~std::uint64_t{0};
  for (int k = 0; k < cycles; ++k) {
    const std::int64_t now = Stream{ccd_fps, phase_ms}.at(static_cast<std::uint64_t>(k));
    const FramePair<Stamp> pair = closest_pair(ccd.at(now), thermal.at(now), paired_ccd);
    if (pair.visible == nullptr || pair.infrared == nullptr) continue;
    paired_ccd = pair.visible->sequence;
    pairs.push_back({now, *pair.visible, *pair.infrared});
  }
  return pairs;
}

TEST(FramePairing, PairsEqualRatesInStepWithAConstantOffset) {
  const std::vector<Paired> pairs = run(Camera({30}), Camera({30, 4.0}), 30, 10.0, 300);
  ASSERT_EQ(pairs.size(), 300u);
  for (const Paired& p : pairs) {
    EXPECT_EQ(p.visible.sequence, p.infrared.sequence);
    EXPECT_EQ(p.apart_ns(), 4 * ms);
  }
}

// Across rates each cycle's pair is the closest of all the frames exposed so far: the newest two
// of each camera always hold it, since a frame older than both newest ones is farther in time.
TEST(FramePairing, PairsTheNearestFrameAcrossRates) {
  for (const auto& [ccd_fps, thermal_fps] :
       {std::pair{25.0, 9.0}, std::pair{30.0, 9.0}, std::pair{25.0, 30.0}}) {
    const Stream thermal{thermal_fps, 3.0};
    const std::vector<Paired> pairs = run(Camera({ccd_fps}), Camera(thermal), ccd_fps, 0.5, 200);
    ASSERT_GT(pairs.size(), 190u);
    for (const Paired& p : pairs) {
      std::int64_t nearest = INT64_MAX;
      for (std::uint64_t i = 0; thermal.at(i) <= p.cycle_ns; ++i)
        nearest = std::min(nearest, std::abs(thermal.at(i) - p.visible.timestamp_ns));
      EXPECT_EQ(p.apart_ns(), nearest)
          << ccd_fps << " / " << thermal_fps << " Hz, CCD frame " << p.visible.sequence;
    }
  }
}

TEST(FramePairing, ResumesInStepAfterAThermalPause) {
  const std::vector<Paired> pairs = run(Camera({30}), Camera({30, 4.0}, 2.0, 2.5), 30, 10.0, 150);
  for (const Paired& p : pairs) {
    const double t = static_cast<double>(p.visible.timestamp_ns) / 1e9;
    if (t >= 2.0 && t < 2.5) {
      EXPECT_LT(p.infrared.timestamp_ns, 2'000'000'000) << t;  // the newest before the pause
    } else {
      EXPECT_EQ(p.visible.sequence, p.infrared.sequence) << t;
    }
  }
}

// A thermal frame closer to the CCD frame paired last cycle pairs with the new CCD frame or not
// at all: a CCD frame is tracked once.
TEST(FramePairing, NeverPairsACcdFrameTwice) {
  const Stamp ccd_before{0, 7};
  const Stamp ccd{33 * ms, 8};
  const Stamp thermal_before{-30 * ms, 3};
  const Stamp thermal{1 * ms, 4};
  const FramePair<Stamp> fresh =
      closest_pair<Stamp>({&ccd, &ccd_before}, {&thermal, &thermal_before}, 6);
  EXPECT_EQ(fresh.visible, &ccd_before);  // 1 ms apart, and CCD frame 7 not yet paired
  const FramePair<Stamp> again =
      closest_pair<Stamp>({&ccd, &ccd_before}, {&thermal, &thermal_before}, 7);
  EXPECT_EQ(again.visible, &ccd);
  EXPECT_EQ(again.infrared, &thermal);
  const FramePair<Stamp> alone = closest_pair<Stamp>({&ccd, nullptr}, {}, 7);
  EXPECT_EQ(alone.visible, &ccd);
  EXPECT_EQ(alone.infrared, nullptr);
}

}  // namespace
}  // namespace rgbt::rig
