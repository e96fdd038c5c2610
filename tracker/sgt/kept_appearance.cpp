// The kept appearance's update and the agreement of a box with it.
#include "tracker/sgt/kept_appearance.h"

#include <algorithm>

namespace rgbt::sgt {

void KeptAppearance::reset(int modalities, const std::array<BoxPatches, max_modalities>& patches) {
  modalities_ = modalities;
  for (int m = 0; m < modalities_; ++m) {
    const auto i = static_cast<std::size_t>(m);
    first_[i] = patches[i];
    running_[i] = patches[i];
  }
}

void KeptAppearance::keep(const std::array<BoxPatches, max_modalities>& patches) {
  for (int m = 0; m < modalities_; ++m) {
    const auto i = static_cast<std::size_t>(m);
    running_[i] = (1 - keep_rate_) * running_[i] + keep_rate_ * patches[i];
    // Unit columns again, so that a residual stays in [0, 2].
    for (int p = 0; p < patch_count; ++p)
      running_[i].col(p) /= std::max(running_[i].col(p).norm(), Real{1e-6f});
  }
}

std::array<double, max_modalities> KeptAppearance::agreement(
    const std::array<BoxPatches, max_modalities>& patches,
    const PatchWeights& patch_weights) const {
  std::array<double, max_modalities> agreement{};
  for (int m = 0; m < modalities_; ++m) {
    const auto i = static_cast<std::size_t>(m);
    // ‖a − b‖² = 2 − 2 cos for unit columns: the smaller residual is the higher mean cosine.
    const Real residual = std::min(appearance_residual(patches[i], first_[i], patch_weights),
                                   appearance_residual(patches[i], running_[i], patch_weights));
    agreement[i] = 1.0 - residual / 2.0;
  }
  return agreement;
}

}  // namespace rgbt::sgt
