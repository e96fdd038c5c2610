// The scale filter: each size of the pyramid resampled to one small template per band, described
// by cell histograms of gradient orientation, then a correlation filter along the sizes solved
// per DFT bin.
#include "tracker/sgt/scale_filter.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "tracker/sgt/orientation_bins.h"

namespace rgbt::sgt {
namespace {

using Complex = std::complex<float>;

}  // namespace

ScaleFilter::ScaleFilter(const ScaleFilterParams& params) : params_(params) {
  const int s = params.scales;
  if (s < 3 || s > max_scales || s % 2 == 0)
    throw std::invalid_argument("scale filter: an odd number of sizes from 3 to 65");
  frequencies_ = (s + 1) / 2;
  const int centre = (s - 1) / 2;
  const double sigma = params.sigma_factor * std::sqrt(static_cast<double>(s));
  for (int n = 0; n < s; ++n) {
    factors_.push_back(std::pow(params.step, n - centre));
    window_.push_back(
        static_cast<float>(0.5 - 0.5 * std::cos(2.0 * std::numbers::pi * (n + 1) / (s + 1))));
  }
  twiddle_.resize(static_cast<std::size_t>(s * frequencies_));
  for (int k = 0; k < frequencies_; ++k) {
    Complex label{};
    for (int n = 0; n < s; ++n) {
      const double phase = -2.0 * std::numbers::pi * k * n / s;
      Complex& twiddle = twiddle_[static_cast<std::size_t>(n * frequencies_ + k)];
      twiddle = {static_cast<float>(std::cos(phase)), static_cast<float>(std::sin(phase))};
      const double g = std::exp(-0.5 * (n - centre) * (n - centre) / (sigma * sigma));
      label += static_cast<float>(g) * twiddle;
    }
    label_.push_back(label);
  }
  const int most_features = max_modalities * max_cells * features_per_cell;
  template_.assign(static_cast<std::size_t>(max_cells * cell * cell), 0.0f);
  // A template's longest side: all its cells in one row.
  template_column_.resize(static_cast<std::size_t>(max_cells * cell));
  row_bin_.resize(template_column_.size());
  row_magnitude_.resize(template_column_.size());
  sizes_.assign(static_cast<std::size_t>(most_features * s), 0.0f);
  spectrum_.assign(static_cast<std::size_t>(most_features * frequencies_), Complex{});
  numerator_.assign(spectrum_.size(), Complex{});
  denominator_.assign(static_cast<std::size_t>(frequencies_), 0.0f);
  response_.assign(static_cast<std::size_t>(frequencies_), Complex{});
}

// The template keeps the box's aspect and holds at most `template_area` pixels in whole cells.
void ScaleFilter::start(const std::array<GreyPlane, max_modalities>& bands, const RegionBox& box) {
  const double shrink = std::min(1.0, std::sqrt(params_.template_area / (box.w * box.h)));
  cells_x_ = std::max(1, static_cast<int>(box.w * shrink / cell));
  cells_y_ = std::max(1, static_cast<int>(box.h * shrink / cell));
  while (cells_x_ * cells_y_ > max_cells) {
    if (cells_x_ >= cells_y_)
      --cells_x_;
    else
      --cells_y_;
  }
  features_ = max_modalities * cells_x_ * cells_y_ * features_per_cell;
  share_between_cells(cells_x_, column_share_);
  share_between_cells(cells_y_, row_share_);
  describe_sizes(bands, box);
  described_.reset();
  update_model(1.0);
}

void ScaleFilter::learn(const std::array<GreyPlane, max_modalities>& bands, const RegionBox& box) {
  if (described_ != box) describe_sizes(bands, box);
  described_.reset();
  update_model(params_.learning_rate);
}

// y(n) = Σ_k Y_k e^(2πi k n / S) with Y_k = Σ_d A_dk Z_dk / (B_k + λ), the bins above S/2 being
// the conjugates of those below: twice the real part of each bin from 1 up.
double ScaleFilter::estimate(const std::array<GreyPlane, max_modalities>& bands,
                             const RegionBox& box) {
  describe_sizes(bands, box);
  described_ = box;
  for (int k = 0; k < frequencies_; ++k) {
    Complex sum{};
    for (int d = 0; d < features_; ++d) {
      const auto i = static_cast<std::size_t>(d * frequencies_ + k);
      sum += numerator_[i] * spectrum_[i];
    }
    response_[static_cast<std::size_t>(k)] =
        sum / (denominator_[static_cast<std::size_t>(k)] + static_cast<float>(params_.lambda));
  }
  const int s = params_.scales;
  float peak = -std::numeric_limits<float>::infinity();
  int best = (s - 1) / 2;
  for (int n = 0; n < s; ++n) {
    float y = response_[0].real();
    for (int k = 1; k < frequencies_; ++k) {
      // e^(+2πi k n / S) is the conjugate of the forward twiddle.
      y += 2.0f * (response_[static_cast<std::size_t>(k)] *
                   std::conj(twiddle_[static_cast<std::size_t>(n * frequencies_ + k)]))
                      .real();
    }
    if (y > peak) {
      peak = y;
      best = n;
    }
  }
  return factors_[static_cast<std::size_t>(best)];
}

// Every size of the pyramid around the box's centre, each band's template described and
// tapered. The bands count alike: weighted by SGT's modality weights, which fall with the
// separability guard as a box slips off its target, the filter's sizes on the rendered targets
// of sgt_core_test.cpp and the tuning set's MSR were worse (docs/sgt.md, "Scale").
void ScaleFilter::describe_sizes(const std::array<GreyPlane, max_modalities>& bands,
                                 const RegionBox& box) {
  const int per_band = cells_x_ * cells_y_ * features_per_cell;
  const double cx = box.x + box.w / 2.0;
  const double cy = box.y + box.h / 2.0;
  for (int n = 0; n < params_.scales; ++n) {
    const double w = box.w * factors_[static_cast<std::size_t>(n)];
    const double h = box.h * factors_[static_cast<std::size_t>(n)];
    float* out = sizes_.data() + static_cast<std::ptrdiff_t>(n) * features_;
    const float taper = window_[static_cast<std::size_t>(n)];
    for (std::size_t m = 0; m < max_modalities; ++m, out += per_band) {
      if (bands[m].pixels == nullptr) {
        std::fill_n(out, per_band, 0.0f);
        continue;
      }
      sample_template(bands[m], cx - w / 2.0, cy - h / 2.0, w, h);
      describe_template(out);
      for (int d = 0; d < per_band; ++d) out[d] *= taper;
    }
  }
  transform();
}

// Where a bilinear sample at region coordinate `at` (pixel centres at k + 0.5) falls along a side
// of `length` pixels: the two pixels it blends and the second one's weight, the border repeated.
ScaleFilter::BilinearStep ScaleFilter::bilinear_step(double at, int length) {
  const double f = std::clamp(at - 0.5, 0.0, length - 1.0);
  const int first = std::min(static_cast<int>(f), std::max(length - 2, 0));
  return {first, std::min(first + 1, length - 1), static_cast<float>(f - first)};
}

void ScaleFilter::sample_template(const GreyPlane& band, double left, double top, double w,
                                  double h) {
  const int tw = cells_x_ * cell;
  const int th = cells_y_ * cell;
  // Every row blends the same columns: they are found once per size, not once per pixel.
  for (int u = 0; u < tw; ++u)
    template_column_[static_cast<std::size_t>(u)] =
        bilinear_step(left + (u + 0.5) * w / tw, band.width);
  for (int v = 0; v < th; ++v) {
    const BilinearStep row = bilinear_step(top + (v + 0.5) * h / th, band.height);
    const float* row0 = band.pixels + static_cast<std::ptrdiff_t>(row.first) * band.width;
    const float* row1 = band.pixels + static_cast<std::ptrdiff_t>(row.second) * band.width;
    float* out = template_.data() + static_cast<std::ptrdiff_t>(v) * tw;
    for (int u = 0; u < tw; ++u) {
      const BilinearStep& column = template_column_[static_cast<std::size_t>(u)];
      const float above =
          row0[column.first] + column.weight * (row0[column.second] - row0[column.first]);
      const float below =
          row1[column.first] + column.weight * (row1[column.second] - row1[column.first]);
      out[u] = above + row.weight * (below - above);
    }
  }
}

// Per cell: the orientation histogram of the template's gradients, normalised by its mass and a
// floor as the region's patch histograms are. Gradients only, as the filter's paper describes
// sizes (the cells' mean grey levels were tried as well: docs/sgt.md).
void ScaleFilter::describe_template(float* out) {
  const int tw = cells_x_ * cell;
  const int th = cells_y_ * cell;
  std::fill_n(out, cells_x_ * cells_y_ * features_per_cell, 0.0f);
  for (int v = 0; v < th; ++v) {
    const float* row = template_.data() + static_cast<std::ptrdiff_t>(v) * tw;
    const float* up = template_.data() + static_cast<std::ptrdiff_t>(std::max(v - 1, 0)) * tw;
    const float* down =
        template_.data() + static_cast<std::ptrdiff_t>(std::min(v + 1, th - 1)) * tw;
    // The row's gradients in one pass the compiler vectorises, then their votes.
    row_gradients(row, up, down, tw, row_bin_.data(), row_magnitude_.data());
    for (int u = 0; u < tw; ++u) {
      const int bin = row_bin_[static_cast<std::size_t>(u)];
      for (const CellShare& across : column_share_[static_cast<std::size_t>(u)]) {
        const float share = row_magnitude_[static_cast<std::size_t>(u)] * across.weight;
        for (const CellShare& down_share : row_share_[static_cast<std::size_t>(v)]) {
          out[(down_share.cell * cells_x_ + across.cell) * features_per_cell + bin] +=
              share * down_share.weight;
        }
      }
    }
  }
  constexpr float pixels = cell * cell;
  for (int c = 0; c < cells_x_ * cells_y_; ++c) {
    float* features = out + c * features_per_cell;
    float mass = 0.0f;
    for (int b = 0; b < bins; ++b) mass += features[b];
    const float norm = 1.0f / (mass + gradient_floor_per_pixel * pixels);
    for (int b = 0; b < bins; ++b) features[b] *= norm;
  }
}

// A template pixel's vote goes to the two cells whose centres it lies between, in proportion to
// its nearness, so that an edge moving within a cell moves its weight smoothly to the next.
void ScaleFilter::share_between_cells(int cells, std::vector<std::array<CellShare, 2>>& shares) {
  shares.resize(static_cast<std::size_t>(cells * cell));
  for (int p = 0; p < cells * cell; ++p) {
    const double at = (p + 0.5) / cell - 0.5;  // in cells, 0 at the first cell's centre
    const int first = static_cast<int>(std::floor(at));
    const auto far = static_cast<float>(at - first);
    shares[static_cast<std::size_t>(p)] = {CellShare{std::clamp(first, 0, cells - 1), 1.0f - far},
                                           CellShare{std::clamp(first + 1, 0, cells - 1), far}};
  }
}

// Each feature's DFT along the sizes, bins 0 … (S − 1) / 2: the sizes read in the order they are
// stored, each size's terms added to every feature's bins in turn (the same sums, term by term).
void ScaleFilter::transform() {
  const int s = params_.scales;
  std::fill_n(spectrum_.begin(), features_ * frequencies_, Complex{});
  for (int n = 0; n < s; ++n) {
    const float* size = sizes_.data() + static_cast<std::ptrdiff_t>(n) * features_;
    const Complex* twiddles = twiddle_.data() + static_cast<std::ptrdiff_t>(n) * frequencies_;
    for (int d = 0; d < features_; ++d) {
      Complex* bins_of_d = spectrum_.data() + static_cast<std::ptrdiff_t>(d) * frequencies_;
      for (int k = 0; k < frequencies_; ++k) bins_of_d[k] += size[d] * twiddles[k];
    }
  }
}

// A_dk ← (1 − η) A_dk + η G_k conj(X_dk); B_k ← (1 − η) B_k + η Σ_d |X_dk|².
void ScaleFilter::update_model(double rate) {
  const auto eta = static_cast<float>(rate);
  for (int k = 0; k < frequencies_; ++k) {
    float energy = 0.0f;
    for (int d = 0; d < features_; ++d) {
      const auto i = static_cast<std::size_t>(d * frequencies_ + k);
      numerator_[i] = (1.0f - eta) * numerator_[i] +
                      eta * label_[static_cast<std::size_t>(k)] * std::conj(spectrum_[i]);
      energy += std::norm(spectrum_[i]);
    }
    auto& b = denominator_[static_cast<std::size_t>(k)];
    b = (1.0f - eta) * b + eta * energy;
  }
}

}  // namespace rgbt::sgt
