// Pairing across rates, clock drift and a thermal camera's flat-field pause.
#include "drivers/camera/frame_pairing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace rgbt::drivers {
namespace {

constexpr std::int64_t ms = 1'000'000;

struct Stream {
  double fps;
  double offset_ms = 0.0;
  double drift = 0.0;  // fractional rate error of this camera's clock
  std::int64_t at(std::uint64_t k) const {
    return static_cast<std::int64_t>(
        std::llround((offset_ms + 1000.0 * static_cast<double>(k) / (fps * (1.0 + drift))) * ms));
  }
};

// Feeds both streams in time order for `seconds`, skipping infrared frames inside `pause`.
std::vector<FramePair> pair_streams(FramePairer& pairer, const Stream& visible,
                                    const Stream& infrared, double seconds, double pause_from = -1,
                                    double pause_to = -1) {
  std::vector<FramePair> pairs;
  std::uint64_t v = 0;
  std::uint64_t i = 0;
  const auto end = static_cast<std::int64_t>(seconds * 1000) * ms;
  while (visible.at(v) < end || infrared.at(i) < end) {
    if (visible.at(v) <= infrared.at(i)) {
      pairer.push_visible({visible.at(v), v, 0});
      ++v;
    } else {
      const double t = static_cast<double>(infrared.at(i)) / ms / 1000.0;
      if (!(t >= pause_from && t < pause_to)) pairer.push_infrared({infrared.at(i), i, 0});
      ++i;
    }
    while (auto pair = pairer.next()) pairs.push_back(*pair);
  }
  while (auto pair = pairer.next(true)) pairs.push_back(*pair);
  return pairs;
}

TEST(FramePairer, PairsEqualRatesWithAConstantOffset) {
  FramePairer pairer(10 * ms);
  const std::vector<FramePair> pairs = pair_streams(pairer, {30}, {30, 4.0}, 10);
  ASSERT_EQ(pairs.size(), 300u);
  for (const FramePair& p : pairs) EXPECT_EQ(p.visible.sequence, p.infrared.sequence);
  EXPECT_EQ(pairer.counters().unpaired_visible + pairer.counters().unpaired_infrared, 0u);
}

TEST(FramePairer, PairsEachThermalFrameWithTheNearestCcdFrameAcrossRates) {
  for (const auto& [ccd, thermal] :
       {std::pair{25.0, 9.0}, std::pair{30.0, 9.0}, std::pair{25.0, 30.0}}) {
    FramePairer pairer(static_cast<std::int64_t>(500.0 / std::max(ccd, thermal)) * ms + ms);
    const Stream visible{ccd};
    const Stream infrared{thermal, 3.0};
    const std::vector<FramePair> pairs = pair_streams(pairer, visible, infrared, 20);
    ASSERT_GT(pairs.size(), static_cast<std::size_t>(19 * std::min(ccd, thermal)))
        << ccd << "/" << thermal;
    for (const FramePair& p : pairs) {
      // No other CCD frame is nearer to the thermal one than its partner.
      const double period = 1000.0 / ccd * ms;
      EXPECT_LE(std::llabs(p.skew_ns()), static_cast<std::int64_t>(period / 2) + ms)
          << ccd << "/" << thermal;
    }
  }
}

TEST(FramePairer, StaysInStepUnderClockDrift) {
  // Ten frames of drift over 20,000, as reported for real pairs; a bound of half a period.
  FramePairer pairer(17 * ms);
  const std::vector<FramePair> pairs =
      pair_streams(pairer, {30}, {30, 0.0, 10.0 / 20000.0}, 20000.0 / 30.0);
  // The thermal clock runs fast: it makes about ten frames more, which find no partner.
  EXPECT_GE(pairs.size(), 19985u);
  EXPECT_LE(pairer.counters().unpaired_infrared, 12u);
  for (const FramePair& p : pairs) EXPECT_LE(std::llabs(p.skew_ns()), 17 * ms);
  // Its sequence leads more and more, never by jumps back.
  std::uint64_t lead = 0;
  for (const FramePair& p : pairs) {
    ASSERT_GE(p.infrared.sequence, p.visible.sequence);
    EXPECT_GE(p.infrared.sequence - p.visible.sequence, lead);
    lead = p.infrared.sequence - p.visible.sequence;
  }
  EXPECT_GE(lead, 9u);
  EXPECT_LE(lead, 11u);
}

TEST(FramePairer, ResumesInStepAfterAThermalPause) {
  FramePairer pairer(10 * ms);
  const std::vector<FramePair> pairs = pair_streams(pairer, {30}, {30, 2.0}, 10, 4.0, 4.5);
  // 15 thermal frames missing: their CCD partners are unpaired; every pair still matches.
  EXPECT_EQ(pairs.size(), 300u - 15u);
  EXPECT_EQ(pairer.counters().unpaired_visible, 15u);
  for (const FramePair& p : pairs) EXPECT_EQ(p.visible.sequence, p.infrared.sequence);
}

TEST(FramePairer, GivesUpFramesNoPartnerCanReach) {
  FramePairer pairer(5 * ms);
  pairer.push_visible({0, 0, 0});
  pairer.push_visible({100 * ms, 1, 0});
  pairer.push_infrared({50 * ms, 0, 0});
  pairer.push_infrared({101 * ms, 1, 0});
  const auto pair = pairer.next(true);
  ASSERT_TRUE(pair);
  EXPECT_EQ(pair->visible.sequence, 1u);
  EXPECT_EQ(pair->infrared.sequence, 1u);
  EXPECT_EQ(pairer.counters().unpaired_visible, 1u);
  EXPECT_EQ(pairer.counters().unpaired_infrared, 1u);
}

}  // namespace
}  // namespace rgbt::drivers
