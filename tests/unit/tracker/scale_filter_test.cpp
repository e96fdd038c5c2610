// The scale filter alone, on grey planes drawn in memory: learned on a target at one size, it
// reports the factor by which the same target has grown or shrunk.
#include "tracker/sgt/scale_filter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace rgbt::sgt {
namespace {

constexpr int side = 200;
constexpr double centre = side / 2.0;

// A grey plane holding a textured target of size w × h centred in it, on a background of fixed
// noise. The texture is drawn in the target's own coordinates, so a larger target is the same
// target nearer.
std::vector<float> draw(double w, double h) {
  std::vector<float> pixels(static_cast<std::size_t>(side * side));
  std::uint32_t noise = 12345;
  for (int y = 0; y < side; ++y) {
    for (int x = 0; x < side; ++x) {
      noise = noise * 1664525u + 1013904223u;
      const double u = (x + 0.5 - (centre - w / 2.0)) / w;
      const double v = (y + 0.5 - (centre - h / 2.0)) / h;
      const bool inside = u >= 0.0 && u < 1.0 && v >= 0.0 && v < 1.0;
      const bool stripe = static_cast<int>(u * 5.0) % 2 == 0;
      const bool ring = std::hypot(u - 0.5, v - 0.35) < 0.2;
      pixels[static_cast<std::size_t>(y * side + x)] =
          inside ? (ring     ? 240.0f
                    : stripe ? 180.0f
                             : 70.0f)
                 : 90.0f + static_cast<float>(noise >> 27);
    }
  }
  return pixels;
}

double found_factor(double growth) {
  constexpr double w = 40.0;
  constexpr double h = 60.0;
  const RegionBox box{centre - w / 2.0, centre - h / 2.0, w, h};
  const std::vector<float> first = draw(w, h);
  const std::vector<float> later = draw(w * growth, h * growth);
  ScaleFilter filter;
  filter.start({GreyPlane{first.data(), side, side}, GreyPlane{}}, box);
  return filter.estimate({GreyPlane{later.data(), side, side}, GreyPlane{}}, box);
}

// The pyramid's steps are 2%: the factor found is the step nearest the true growth.
TEST(ScaleFilter, FindsATargetGrownByTenPercent) { EXPECT_NEAR(found_factor(1.1), 1.1, 0.021); }

TEST(ScaleFilter, FindsATargetShrunkByTenPercent) { EXPECT_NEAR(found_factor(0.9), 0.9, 0.019); }

TEST(ScaleFilter, KeepsTheSizeOfATargetThatKeptItsOwn) { EXPECT_EQ(found_factor(1.0), 1.0); }

TEST(ScaleFilter, RefusesAnEvenOrOversizedPyramid) {
  ScaleFilterParams params;
  params.scales = 32;
  EXPECT_THROW(ScaleFilter{params}, std::invalid_argument);
  params.scales = ScaleFilter::max_scales + 2;
  EXPECT_THROW(ScaleFilter{params}, std::invalid_argument);
}

}  // namespace
}  // namespace rgbt::sgt
