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
// signs are read the other way instead. In bit operations, without a branch for noise to
// mispredict, a loop over a row's gradients vectorises.
inline int orientation_bin(float gx, float gy) {
  const int turned = (gy < 0.0f) | ((gy == 0.0f) & (gx < 0.0f));
  int bin = 0;
  for (int k = 0; k < bins - 1; ++k) {
    const float side = gy * orientation_boundary.cosine[k] - gx * orientation_boundary.sine[k];
    bin += (turned & (side <= 0.0f)) | ((1 - turned) & (side >= 0.0f));
  }
  return bin;
}

// A row's gradients by central differences, one-sided at its ends, as orientation bins and
// magnitudes; `up` and `down` are the rows above and below it (the row itself at a border). The
// inner columns run in a loop of their own, which the compiler vectorises (width at least 2).
inline void row_gradients(const float* row, const float* up, const float* down, int width,
                          int* __restrict bin, float* __restrict magnitude) {
  const auto take = [&](int u, float gx) {
    const float gy = down[u] - up[u];
    bin[u] = orientation_bin(gx, gy);
    magnitude[u] = std::sqrt(gx * gx + gy * gy);
  };
  take(0, row[1] - row[0]);
  for (int u = 1; u < width - 1; ++u) take(u, row[u + 1] - row[u - 1]);
  take(width - 1, row[width - 1] - row[width - 2]);
}

}  // namespace rgbt::sgt
