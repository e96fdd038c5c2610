// Bilinear resampling, per-pixel colour and gradient-orientation bins, and integral histograms.
#include "tracker/sgt/region_features.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace rgbt::sgt {
namespace {

// A flat patch's few noisy gradients must not be stretched into a confident histogram.
constexpr float gradient_floor_per_pixel = 4.0f;

int colour_bin(float value) {
  return std::min(bins - 1, static_cast<int>(value * (bins / 256.0f)));
}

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

// Unsigned orientation (a dark-to-bright edge is a bright-to-dark one): the angle θ ∈ [0, π)
// passes boundary φ exactly when sin(θ − φ) ∝ gy cos φ − gx sin φ is not negative.
int orientation_bin(float gx, float gy) {
  static const OrientationBoundaries boundary;
  if (gy < 0.0f || (gy == 0.0f && gx < 0.0f)) {
    gx = -gx;
    gy = -gy;
  }
  int bin = 0;
  for (int k = 0; k < bins - 1; ++k) bin += gy * boundary.cosine[k] - gx * boundary.sine[k] >= 0.0f;
  return bin;
}

}  // namespace

RegionFeatures::RegionFeatures(int colour_channels, int region_side)
    : colour_channels_(colour_channels),
      side_(region_side),
      bins_per_patch_((colour_channels + 1) * bins),
      samples_(static_cast<std::size_t>(region_side * region_side * colour_channels)),
      grey_(static_cast<std::size_t>(region_side * region_side)),
      integral_(static_cast<std::size_t>((region_side + 1) * (region_side + 1) * bins_per_patch_)) {
  if (colour_channels != 1 && colour_channels != 3) {
    throw std::invalid_argument("RegionFeatures: 1 or 3 colour channels");
  }
}

double RegionFeatures::build(const cv::Mat& frame, const RegionGeometry& geometry, double dx,
                             double dy) {
  if (geometry.width > side_ || geometry.height > side_ || geometry.width < 2 ||
      geometry.height < 2) {
    throw std::logic_error("search region outside the capacity it was built for");
  }
  width_ = geometry.width;
  height_ = geometry.height;
  resample(frame, geometry, dx, dy);
  return accumulate();
}

void RegionFeatures::resample(const cv::Mat& frame, const RegionGeometry& g, double dx, double dy) {
  const int cols = frame.cols;
  const int rows = frame.rows;
  const int c = colour_channels_;
  for (int v = 0; v < height_; ++v) {
    // Centre of region pixel v in frame coordinates; outside the frame the border repeats.
    const double fy = std::clamp(g.origin_y + (v + 0.5) / g.scale - 0.5 + dy, 0.0, rows - 1.0);
    const int y0 = std::min(static_cast<int>(fy), rows - 2 < 0 ? 0 : rows - 2);
    const int y1 = std::min(y0 + 1, rows - 1);
    const float wy = static_cast<float>(fy - y0);
    const std::uint8_t* row0 = frame.ptr<std::uint8_t>(y0);
    const std::uint8_t* row1 = frame.ptr<std::uint8_t>(y1);
    for (int u = 0; u < width_; ++u) {
      const double fx = std::clamp(g.origin_x + (u + 0.5) / g.scale - 0.5 + dx, 0.0, cols - 1.0);
      const int x0 = std::min(static_cast<int>(fx), cols - 2 < 0 ? 0 : cols - 2);
      const int x1 = std::min(x0 + 1, cols - 1);
      const float wx = static_cast<float>(fx - x0);
      float* out = &samples_[static_cast<std::size_t>((v * width_ + u) * c)];
      for (int k = 0; k < c; ++k) {
        const float top = row0[x0 * c + k] + wx * (row0[x1 * c + k] - row0[x0 * c + k]);
        const float bottom = row1[x0 * c + k] + wx * (row1[x1 * c + k] - row1[x0 * c + k]);
        out[k] = top + wy * (bottom - top);
      }
      // BGR luma weights; a grey image is its own grey.
      grey_[static_cast<std::size_t>(v * width_ + u)] =
          c == 3 ? 0.114f * out[0] + 0.587f * out[1] + 0.299f * out[2] : out[0];
    }
  }
}

double RegionFeatures::accumulate() {
  const int b = bins_per_patch_;
  const int stride = (width_ + 1) * b;
  std::fill_n(integral_.begin(), stride, 0.0f);
  double sum = 0.0;
  double sum_sq = 0.0;
  for (int v = 0; v < height_; ++v) {
    std::array<float, max_bins> running{};
    float* row = &integral_[static_cast<std::size_t>((v + 1) * stride)];
    const float* above = row - stride;
    std::fill_n(row, b, 0.0f);
    for (int u = 0; u < width_; ++u) {
      const std::size_t at = static_cast<std::size_t>(v * width_ + u);
      const float* colour = &samples_[at * colour_channels_];
      for (int k = 0; k < colour_channels_; ++k) running[k * bins + colour_bin(colour[k])] += 1.0f;
      // Central differences, one-sided at the region's border.
      const int ul = std::max(u - 1, 0), ur = std::min(u + 1, width_ - 1);
      const int vu = std::max(v - 1, 0), vd = std::min(v + 1, height_ - 1);
      const float gx = grey_[v * width_ + ur] - grey_[v * width_ + ul];
      const float gy = grey_[vd * width_ + u] - grey_[vu * width_ + u];
      running[colour_channels_ * bins + orientation_bin(gx, gy)] += std::sqrt(gx * gx + gy * gy);
      float* cell = row + (u + 1) * b;
      const float* cell_above = above + (u + 1) * b;
      for (int k = 0; k < b; ++k) cell[k] = cell_above[k] + running[k];
      sum += grey_[at];
      sum_sq += static_cast<double>(grey_[at]) * grey_[at];
    }
  }
  const double n = static_cast<double>(width_) * height_;
  const double mean = sum / n;
  return std::sqrt(std::max(0.0, sum_sq / n - mean * mean));
}

void RegionFeatures::describe(const RegionBox& box, float* out) const {
  std::array<int, patches_per_side + 1> xs{};
  std::array<int, patches_per_side + 1> ys{};
  for (int k = 0; k <= patches_per_side; ++k) {
    xs[k] =
        std::clamp(static_cast<int>(std::lround(box.x + box.w * k / patches_per_side)), 0, width_);
    ys[k] =
        std::clamp(static_cast<int>(std::lround(box.y + box.h * k / patches_per_side)), 0, height_);
  }
  const int b = bins_per_patch_;
  const int stride = (width_ + 1) * b;
  const float* integral = integral_.data();
  for (int py = 0; py < patches_per_side; ++py) {
    for (int px = 0; px < patches_per_side; ++px) {
      float* patch = out + (py * patches_per_side + px) * b;
      const float* a = integral + ys[py] * stride + xs[px] * b;
      const float* bb = integral + ys[py] * stride + xs[px + 1] * b;
      const float* c = integral + ys[py + 1] * stride + xs[px] * b;
      const float* d = integral + ys[py + 1] * stride + xs[px + 1] * b;
      const float area = static_cast<float>((xs[px + 1] - xs[px]) * (ys[py + 1] - ys[py]));
      const float colour_scale = area > 0.0f ? 1.0f / area : 0.0f;
      for (int k = 0; k < colour_channels_ * bins; ++k)
        patch[k] = (d[k] - bb[k] - c[k] + a[k]) * colour_scale;
      float gradient_mass = 0.0f;
      for (int k = colour_channels_ * bins; k < b; ++k) {
        patch[k] = d[k] - bb[k] - c[k] + a[k];
        gradient_mass += patch[k];
      }
      const float gradient_scale =
          1.0f / (gradient_mass + gradient_floor_per_pixel * std::max(area, 1.0f));
      for (int k = colour_channels_ * bins; k < b; ++k) patch[k] *= gradient_scale;
    }
  }
}

}  // namespace rgbt::sgt
