// Bilinear resampling, per-pixel colour and gradient-orientation bins, and integral histograms.
#include "tracker/sgt/region_features.h"

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "tracker/sgt/orientation_bins.h"

namespace rgbt::sgt {
namespace {

template <int size>
using Bins = Eigen::Map<Eigen::Array<float, size, 1>>;
template <int size>
using ConstBins = Eigen::Map<const Eigen::Array<float, size, 1>>;

int colour_bin(float value) {
  return std::min(bins - 1, static_cast<int>(value * (bins / 256.0f)));
}

// A pixel's votes are added to a row's running sums as whole unit rows (row i: 1 in bin i, 0
// elsewhere), in vector registers: a vote stored into one bin of a sum held in memory made the
// next vector load of that sum wait until the store had gone through (docs/sgt.md, "Three exact
// speed-ups"). A colour channel's 8 bin counts as one vector of the GCC and clang extension: one
// SIMD add on SSE2 and NEON, in narrower pieces where there is none.
using CountLanes = std::uint16_t __attribute__((vector_size(bins * sizeof(std::uint16_t))));

// Built when the program starts: a constant expression cannot assign one lane of a vector type.
template <typename Row>
std::array<Row, bins> unit_rows() {
  std::array<Row, bins> rows{};
  for (int i = 0; i < bins; ++i) rows[static_cast<std::size_t>(i)][i] = 1;
  return rows;
}
const std::array<CountLanes, bins> unit_count = unit_rows<CountLanes>();
const std::array<std::array<float, bins>, bins> unit_mass = unit_rows<std::array<float, bins>>();

}  // namespace

RegionFeatures::RegionFeatures(int colour_channels, int region_side)
    : colour_channels_(colour_channels),
      side_(region_side),
      bins_per_patch_((colour_channels + 1) * bins),
      samples_(static_cast<std::size_t>(region_side * region_side * colour_channels)),
      column_x0_(static_cast<std::size_t>(region_side)),
      column_x1_(static_cast<std::size_t>(region_side)),
      column_wx_(static_cast<std::size_t>(region_side)),
      grey_(static_cast<std::size_t>(region_side * region_side)),
      row_bin_(static_cast<std::size_t>(region_side)),
      row_magnitude_(static_cast<std::size_t>(region_side)),
      counts_(
          static_cast<std::size_t>((region_side + 1) * (region_side + 1) * colour_channels * bins)),
      masses_(static_cast<std::size_t>((region_side + 1) * (region_side + 1) * bins)) {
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
  if (colour_channels_ == 3) {
    resample<3>(frame, geometry, dx, dy);
    return accumulate<3>();
  }
  resample<1>(frame, geometry, dx, dy);
  return accumulate<1>();
}

template <int channels>
void RegionFeatures::resample(const cv::Mat& frame, const RegionGeometry& g, double dx, double dy) {
  const int cols = frame.cols;
  const int rows = frame.rows;
  // Every row samples the same frame columns: centre of region pixel u in frame coordinates,
  // the border repeated outside the frame.
  for (int u = 0; u < width_; ++u) {
    const double fx = std::clamp(g.origin_x + (u + 0.5) / g.scale - 0.5 + dx, 0.0, cols - 1.0);
    const int x0 = std::min(static_cast<int>(fx), cols - 2 < 0 ? 0 : cols - 2);
    column_x0_[static_cast<std::size_t>(u)] = x0 * channels;
    column_x1_[static_cast<std::size_t>(u)] = std::min(x0 + 1, cols - 1) * channels;
    column_wx_[static_cast<std::size_t>(u)] = static_cast<float>(fx - x0);
  }
  for (int v = 0; v < height_; ++v) {
    const double fy = std::clamp(g.origin_y + (v + 0.5) / g.scale - 0.5 + dy, 0.0, rows - 1.0);
    const int y0 = std::min(static_cast<int>(fy), rows - 2 < 0 ? 0 : rows - 2);
    const int y1 = std::min(y0 + 1, rows - 1);
    const float wy = static_cast<float>(fy - y0);
    const std::uint8_t* row0 = frame.ptr<std::uint8_t>(y0);
    const std::uint8_t* row1 = frame.ptr<std::uint8_t>(y1);
    float* out = &samples_[static_cast<std::size_t>(v * width_ * channels)];
    float* grey = &grey_[static_cast<std::size_t>(v * width_)];
    for (int u = 0; u < width_; ++u, out += channels) {
      const std::uint8_t* left0 = row0 + column_x0_[static_cast<std::size_t>(u)];
      const std::uint8_t* right0 = row0 + column_x1_[static_cast<std::size_t>(u)];
      const std::uint8_t* left1 = row1 + column_x0_[static_cast<std::size_t>(u)];
      const std::uint8_t* right1 = row1 + column_x1_[static_cast<std::size_t>(u)];
      const float wx = column_wx_[static_cast<std::size_t>(u)];
      for (int k = 0; k < channels; ++k) {
        const float top = left0[k] + wx * (right0[k] - left0[k]);
        const float bottom = left1[k] + wx * (right1[k] - left1[k]);
        out[k] = top + wy * (bottom - top);
      }
      // BGR luma weights; a grey image is its own grey.
      if constexpr (channels == 3) {
        grey[u] = 0.114f * out[0] + 0.587f * out[1] + 0.299f * out[2];
      } else {
        grey[u] = out[0];
      }
    }
  }
}

template <int channels>
double RegionFeatures::accumulate() {
  constexpr int colour_bins = channels * bins;
  const int count_stride = (width_ + 1) * colour_bins;
  const int mass_stride = (width_ + 1) * bins;
  std::fill_n(counts_.begin(), count_stride, std::uint16_t{0});
  std::fill_n(masses_.begin(), mass_stride, 0.0f);
  double sum = 0.0;
  double sum_sq = 0.0;
  for (int v = 0; v < height_; ++v) {
    std::array<CountLanes, channels> counted{};
    Eigen::Array<float, bins, 1> mass = Eigen::Array<float, bins, 1>::Zero();
    std::uint16_t* count_row = &counts_[static_cast<std::size_t>((v + 1) * count_stride)];
    const std::uint16_t* count_above = count_row - count_stride;
    float* mass_row = &masses_[static_cast<std::size_t>((v + 1) * mass_stride)];
    const float* mass_above = mass_row - mass_stride;
    std::fill_n(count_row, colour_bins, std::uint16_t{0});
    std::fill_n(mass_row, bins, 0.0f);
    const float* grey = &grey_[static_cast<std::size_t>(v * width_)];
    row_gradients(grey, &grey_[static_cast<std::size_t>(std::max(v - 1, 0) * width_)],
                  &grey_[static_cast<std::size_t>(std::min(v + 1, height_ - 1) * width_)], width_,
                  row_bin_.data(), row_magnitude_.data());
    const float* colour = &samples_[static_cast<std::size_t>(v * width_ * channels)];
    for (int u = 0; u < width_; ++u, colour += channels) {
      const auto column = static_cast<std::size_t>(u);
      for (int k = 0; k < channels; ++k) counted[k] += unit_count[colour_bin(colour[k])];
      mass += ConstBins<bins>(unit_mass[row_bin_[column]].data()) * row_magnitude_[column];
      // Sums of counts wrap at 2¹⁶ on a large region; a patch's count, a difference of them, is
      // exact all the same while the patch holds fewer than 65,536 pixels: a box under 2,048
      // region pixels a side, where the region is at most 320.
      std::uint16_t* count_out = count_row + (u + 1) * colour_bins;
      const std::uint16_t* count_in = count_above + (u + 1) * colour_bins;
      for (int k = 0; k < channels; ++k) {
        CountLanes above;
        std::memcpy(&above, count_in + k * bins, sizeof above);
        above += counted[k];
        std::memcpy(count_out + k * bins, &above, sizeof above);
      }
      // Through Eigen the bins are added in SIMD registers; GCC unrolls a plain loop unvectorised.
      Bins<bins>(mass_row + (u + 1) * bins) = ConstBins<bins>(mass_above + (u + 1) * bins) + mass;
      sum += grey[u];
      sum_sq += static_cast<double>(grey[u]) * grey[u];
    }
  }
  const double n = static_cast<double>(width_) * height_;
  const double mean = sum / n;
  return std::sqrt(std::max(0.0, sum_sq / n - mean * mean));
}

void RegionFeatures::describe(const RegionBox& box, float* out) const {
  if (colour_channels_ == 3) {
    describe_patches<3, patches_per_side>(box, out);
  } else {
    describe_patches<1, patches_per_side>(box, out);
  }
}

// The same patches as describe() gives, as the inner 8 × 8 of a grid one patch wider on each side.
void RegionFeatures::describe_with_surround(const RegionBox& box, float* out) const {
  const double pw = box.w / patches_per_side;
  const double ph = box.h / patches_per_side;
  const RegionBox grown{box.x - pw, box.y - ph, box.w + 2 * pw, box.h + 2 * ph};
  if (colour_channels_ == 3) {
    describe_patches<3, surround_per_side>(grown, out);
  } else {
    describe_patches<1, surround_per_side>(grown, out);
  }
}

template <int channels, int per_side>
void RegionFeatures::describe_patches(const RegionBox& box, float* out) const {
  std::array<int, per_side + 1> xs{};
  std::array<int, per_side + 1> ys{};
  for (int k = 0; k <= per_side; ++k) {
    xs[k] = std::clamp(static_cast<int>(std::lround(box.x + box.w * k / per_side)), 0, width_);
    ys[k] = std::clamp(static_cast<int>(std::lround(box.y + box.h * k / per_side)), 0, height_);
  }
  constexpr int colour_bins = channels * bins;
  const int count_stride = (width_ + 1) * colour_bins;
  const int mass_stride = (width_ + 1) * bins;
  // Neighbouring patches share corners: the integrals' differences along each of the 9 corner
  // rows first, then one difference of two of those per patch.
  std::array<std::array<std::uint16_t, colour_bins>, (per_side + 1) * per_side> counts_along;
  std::array<Eigen::Array<float, bins, 1>, (per_side + 1) * per_side> masses_along;
  for (int r = 0; r <= per_side; ++r) {
    const std::uint16_t* count_corners = counts_.data() + ys[r] * count_stride;
    const float* mass_corners = masses_.data() + ys[r] * mass_stride;
    for (int px = 0; px < per_side; ++px) {
      const std::uint16_t* right = count_corners + xs[px + 1] * colour_bins;
      const std::uint16_t* left = count_corners + xs[px] * colour_bins;
      auto& along = counts_along[static_cast<std::size_t>(r * per_side + px)];
      for (int i = 0; i < colour_bins; ++i)
        along[i] = static_cast<std::uint16_t>(right[i] - left[i]);
      masses_along[static_cast<std::size_t>(r * per_side + px)] =
          ConstBins<bins>(mass_corners + xs[px + 1] * bins) -
          ConstBins<bins>(mass_corners + xs[px] * bins);
    }
  }
  for (int py = 0; py < per_side; ++py) {
    for (int px = 0; px < per_side; ++px) {
      const auto above = static_cast<std::size_t>(py * per_side + px);
      const auto below = static_cast<std::size_t>((py + 1) * per_side + px);
      float* patch = out + (py * per_side + px) * (colour_bins + bins);
      const float area = static_cast<float>((xs[px + 1] - xs[px]) * (ys[py + 1] - ys[py]));
      const float per_pixel = area > 0.0f ? 1.0f / area : 0.0f;
      for (int i = 0; i < colour_bins; ++i) {
        patch[i] = static_cast<float>(static_cast<std::uint16_t>(counts_along[below][i] -
                                                                 counts_along[above][i])) *
                   per_pixel;
      }
      Bins<bins> gradient(patch + colour_bins);
      gradient = masses_along[below] - masses_along[above];
      gradient /= gradient.sum() + gradient_floor_per_pixel * std::max(area, 1.0f);
    }
  }
}

}  // namespace rgbt::sgt
