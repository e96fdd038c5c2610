// Unsigned gradient-orientation bins without atan2, shared by the region's patch histograms and
// the scale filter's cell histograms.
#pragma once

#include <array>
#include <cmath>
#include <numbers>

#include "tracker/sgt/sgt_params.h"

namespace rgbt::sgt {

// A flat patch's few noisy gradients must not be stretched into a confident histogram: a
// histogram is normalised by its gradient mass plus this much per pixel.
inline constexpr float gradient_floor_per_pixel = 4.0f;

// Bin boundaries k·π/8 as unit directions, so binning compares cross products instead of
// calling atan2 for every pixel.
struct OrientationBoundaries {
  std::array<float, bins - 1> cosine{};
  std::array<float, bins - 1> sine{};
  OrientationBoundaries() {
    for (int k = 1; k < bins; ++k) {
      cosine[k - 1] = std::cos(std::numbers::pi_v<float> * static_cast<float>(k) / bins);
      sine[k - 1] = std::sin(std::numbers::pi_v<float> * static_cast<float>(k) / bins);
    }
  }
};

inline const OrientationBoundaries orientation_boundary;

// Unsigned orientation (a dark-to-bright edge is a bright-to-dark one): the angle θ ∈ [0, π)
// passes boundary φ exactly when sin(θ − φ) ∝ gy cos φ − gx sin φ is not negative. A gradient
// pointing down (or left) is turned round first, which negates each of those terms exactly: their
// signs are read the other way instead, with no branch for noise to mispredict half the time.
inline int orientation_bin(float gx, float gy) {
  const bool turned = (gy < 0.0f) | ((gy == 0.0f) & (gx < 0.0f));
  int bin = 0;
  for (int k = 0; k < bins - 1; ++k) {
    const float side = gy * orientation_boundary.cosine[k] - gx * orientation_boundary.sine[k];
    bin += turned ? side <= 0.0f : side >= 0.0f;
  }
  return bin;
}

}  // namespace rgbt::sgt
