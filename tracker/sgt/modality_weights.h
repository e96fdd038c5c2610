// SGT's modality weights r: eq. (5)'s r-subproblem in closed form, r_m = 2Γ / (R_m + 2Γ), with R_m
// how badly the band's learned appearance of the target reconstructs its patches now.
#pragma once

#include <Eigen/Core>
#include <array>

#include "tracker/sgt/graph_model.h"
#include "tracker/tracker.h"

namespace rgbt::sgt {

// One modality's box patches as unit columns (d × 64).
using BoxPatches = Eigen::Matrix<Real, Eigen::Dynamic, patch_count, Eigen::ColMajor,
                                 max_feature_rows, patch_count>;

// The ŝ-weighted mean squared distance between a box's unit patches and a reference appearance's,
// in [0, 2]: 0 where every patch matches, 2 where every patch is opposite.
Real appearance_residual(const BoxPatches& patches, const BoxPatches& reference,
                         const PatchWeights& patch_weights);

class ModalityWeights {
 public:
  explicit ModalityWeights(const SgtParams& params) : params_(params) {}

  // The first frame's patches are the appearance every later frame is measured against, with
  // weight 1 − ν, as h_0 is in the classifier; r starts at 1.
  void reset(int modalities, const std::array<BoxPatches, max_modalities>& patches);

  // A learning frame: R_m against ν × the last learned appearance + (1 − ν) × the first, each
  // patch weighted by ŝ, then r from R, and the appearance learned from the bands that are not
  // faulty now.
  void learn(const std::array<BoxPatches, max_modalities>& patches,
             const PatchWeights& patch_weights);

  Real weight(int m) const { return r_[static_cast<std::size_t>(m)]; }

 private:
  SgtParams params_;
  int modalities_ = 0;
  int learned_ = 0;  // learning frames since reset
  std::array<BoxPatches, max_modalities> first_;
  std::array<BoxPatches, max_modalities> last_;
  std::array<Real, max_modalities> usual_{};  // mean residual over the first learning frames
  std::array<Real, max_modalities> r_{};
};

}  // namespace rgbt::sgt
