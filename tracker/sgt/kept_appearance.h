// The target's appearance as SGT last trusted it: the first frame's box patches, fixed, and a slow
// mean of the tracking frames' since; a box's agreement with it is the evidence that it is on the
// target, which a model that learns every frame (the SVM) cannot give once it has learned a drift.
#pragma once

#include <array>

#include "tracker/sgt/modality_weights.h"

namespace rgbt::sgt {

class KeptAppearance {
 public:
  explicit KeptAppearance(double keep_rate) : keep_rate_(static_cast<Real>(keep_rate)) {}

  // The first frame's patches, band by band as box_patches() packs the active ones.
  void reset(int modalities, const std::array<BoxPatches, max_modalities>& patches);

  // A frame the tracker trusts: its patches move the running appearance by the keep rate.
  void keep(const std::array<BoxPatches, max_modalities>& patches);

  // Per band (as packed), the ŝ-weighted mean cosine between the box's unit patches and the kept
  // appearance: the better of the first frame's and the running one's. 1 for the first frame's
  // box itself.
  std::array<double, max_modalities> agreement(
      const std::array<BoxPatches, max_modalities>& patches,
      const PatchWeights& patch_weights) const;

 private:
  Real keep_rate_;
  int modalities_ = 0;
  std::array<BoxPatches, max_modalities> first_;
  std::array<BoxPatches, max_modalities> running_;
};

}  // namespace rgbt::sgt
