// One modality's search region: resampled to the tracker's scale, binned, and summed into integral
// histograms so that any box's 64 patch histograms cost corner lookups, not passes over pixels.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "tracker/sgt/sgt_params.h"

namespace rgbt::sgt {

// Where the region lies in the frame: region pixel (u, v) samples frame point
// (origin_x + u / scale, origin_y + v / scale), 0-based frame coordinates.
struct RegionGeometry {
  double origin_x = 0.0;
  double origin_y = 0.0;
  double scale = 1.0;
  int width = 0;
  int height = 0;
};

// A box in region pixels (0-based top-left, width, height).
struct RegionBox {
  double x = 0.0;
  double y = 0.0;
  double w = 0.0;
  double h = 0.0;
  bool operator==(const RegionBox&) const = default;
};

// A region's grey levels (0..255), row by row: what the scale filter samples its sizes from.
struct GreyPlane {
  const float* pixels = nullptr;
  int width = 0;
  int height = 0;
};

class RegionFeatures {
 public:
  static constexpr int max_colour_channels = 3;
  static constexpr int max_bins = (max_colour_channels + 1) * bins;

  // `colour_channels`: 3 for the visible BGR image, 1 for thermal grey.
  RegionFeatures(int colour_channels, int region_side);

  int bins_per_patch() const { return bins_per_patch_; }
  int descriptor_size() const { return bins_per_patch_ * patch_count; }

  // Resamples `frame` (8-bit, colour_channels channels) over the region, shifted by (dx, dy)
  // frame pixels, and rebuilds the integral histograms. Returns the standard deviation of the
  // region's grey levels: near zero for a covered, flat or saturated camera.
  double build(const cv::Mat& frame, const RegionGeometry& geometry, double dx, double dy);

  // The box's patch histograms, patch-major (patch 0 = top-left, row by row), each colour
  // channel's 8 bins summing to 1 and the gradient bins normalised by the patch's gradient mass.
  void describe(const RegionBox& box, float* out) const;
  // The box's patches and the ring of background patches around it: a (8 + 2)² grid over the box
  // grown by one patch on each side, patch-major, normalised as describe() does.
  void describe_with_surround(const RegionBox& box, float* out) const;
  GreyPlane grey() const { return {grey_.data(), width_, height_}; }

 private:
  // Each step is compiled once per channel count, so the per-pixel loops over channels and
  // bins have constant trip counts the compiler unrolls and vectorises.
  template <int channels>
  void resample(const cv::Mat& frame, const RegionGeometry& geometry, double dx, double dy);
  template <int channels>
  double accumulate();
  template <int channels, int per_side>
  void describe_patches(const RegionBox& box, float* out) const;

  int colour_channels_;
  int side_;
  int bins_per_patch_;
  int width_ = 0;
  int height_ = 0;
  std::vector<float> samples_;  // side² × colour channels, 0..255
  std::vector<int> column_x0_;  // per region column: the frame columns it interpolates…
  std::vector<int> column_x1_;
  std::vector<float> column_wx_;      // …and the weight of the right one
  std::vector<float> grey_;           // side²
  std::vector<int> row_bin_;          // per column of the row being summed: its gradient's bin…
  std::vector<float> row_magnitude_;  // …and magnitude
  // The integral histograms, zero row and column first: colour counts ((side + 1)² × colour
  // channels × bins, modulo 2¹⁶: half the bytes of floats to write and read) and gradient masses
  // ((side + 1)² × bins).
  std::vector<std::uint16_t> counts_;
  std::vector<float> masses_;
};

}  // namespace rgbt::sgt
