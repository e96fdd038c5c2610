// The box's size from a one-dimensional discriminative correlation filter over a pyramid of sizes
// around the tracked centre, learned online from the tracked boxes in both bands (docs/sgt.md,
// "Scale: the discriminative filter").
#pragma once

#include <array>
#include <complex>
#include <optional>
#include <vector>

#include "tracker/sgt/region_features.h"
#include "tracker/sgt/sgt_params.h"

namespace rgbt::sgt {

class ScaleFilter {
 public:
  static constexpr int cell = 4;        // template pixels per cell side
  static constexpr int max_cells = 64;  // per band: 512 / 4² = 32 cells, with room to spare
  static constexpr int features_per_cell = bins;  // the cell's orientation histogram
  static constexpr int max_scales = 65;

  explicit ScaleFilter(const ScaleFilterParams& params = {});

  // Sizes the template for `box` (region pixels) and learns its sizes from scratch.
  void start(const std::array<GreyPlane, max_modalities>& bands, const RegionBox& box);
  // Learns the sizes around `box` at the learning rate, on the frame of the last estimate(): at
  // the box that estimate() described, its features are taken again rather than described anew.
  void learn(const std::array<GreyPlane, max_modalities>& bands, const RegionBox& box);
  // The factor by which `box`'s size should change: the pyramid's best-responding size.
  double estimate(const std::array<GreyPlane, max_modalities>& bands, const RegionBox& box);

 private:
  void describe_sizes(const std::array<GreyPlane, max_modalities>& bands, const RegionBox& box);
  void describe_template(float* out);
  void sample_template(const GreyPlane& band, double left, double top, double w, double h);
  struct BilinearStep {
    int first = 0;
    int second = 0;
    float weight = 0.0f;  // of the second
  };
  static BilinearStep bilinear_step(double at, int length);
  struct CellShare {
    int cell = 0;
    float weight = 0.0f;
  };
  static void share_between_cells(int cells, std::vector<std::array<CellShare, 2>>& shares);
  void transform();
  void update_model(double rate);

  ScaleFilterParams params_;
  // The box estimate() last described the sizes around, until learn() takes them: a frame whose
  // size holds learns where it searched, from the same features.
  std::optional<RegionBox> described_;
  int frequencies_ = 0;  // the DFT's bins 0 … (scales − 1) / 2; the rest are their conjugates
  int cells_x_ = 1;
  int cells_y_ = 1;
  int features_ = 0;                           // per size, both bands
  std::vector<double> factors_;                // a^n per size, smallest first
  std::vector<float> window_;                  // Hann taper over the sizes
  std::vector<std::complex<float>> twiddle_;   // e^(−2πi k n / S), size-major
  std::vector<std::complex<float>> label_;     // the desired response's DFT
  std::vector<float> template_;                // one size, one band, resampled
  std::vector<BilinearStep> template_column_;  // per template column: where it samples
  std::vector<int> row_bin_;                   // per template column: one row's gradients
  std::vector<float> row_magnitude_;
  std::vector<std::array<CellShare, 2>> column_share_;  // per template column: its two cells
  std::vector<std::array<CellShare, 2>> row_share_;     // per template row
  std::vector<float> sizes_;                            // features × sizes, size-major
  std::vector<std::complex<float>> spectrum_;           // features × frequencies
  std::vector<std::complex<float>> numerator_;  // the learned filter, features × frequencies
  std::vector<float> denominator_;              // per frequency
  std::vector<std::complex<float>> response_;   // per frequency
};

}  // namespace rgbt::sgt
