// Modality weights from each band's reconstruction by the target's learned appearance, and the Γ
// rule that lets a corrupted band's weight fall (docs/sgt.md, "Modality weights").
#include "tracker/sgt/modality_weights.h"

#include <algorithm>

namespace rgbt::sgt {

Real appearance_residual(const BoxPatches& patches, const BoxPatches& reference,
                         const PatchWeights& patch_weights) {
  const Eigen::Map<const Eigen::Matrix<float, 1, patch_count>> s_hat(patch_weights.data());
  const Real weight_sum = std::max(Real{1e-6f}, s_hat.sum());
  return (s_hat.array() * (patches - reference).colwise().squaredNorm().array()).sum() / weight_sum;
}

void ModalityWeights::reset(int modalities, const std::array<BoxPatches, max_modalities>& patches) {
  modalities_ = modalities;
  learned_ = 0;
  for (int m = 0; m < modalities_; ++m) {
    const auto i = static_cast<std::size_t>(m);
    first_[i] = patches[i];
    last_[i] = patches[i];
    usual_[i] = 0;
    r_[i] = 1;
  }
}

void ModalityWeights::learn(const std::array<BoxPatches, max_modalities>& patches,
                            const PatchWeights& patch_weights) {
  const auto nu = static_cast<Real>(params_.nu);
  const bool calibrating = learned_ < params_.reliability_frames;
  ++learned_;
  for (int m = 0; m < modalities_; ++m) {
    const auto i = static_cast<std::size_t>(m);
    const BoxPatches reference = nu * last_[i] + (1 - nu) * first_[i];
    // Unit columns: a patch's squared distance lies in [0, 2] whatever its histograms' mass.
    const Real residual = appearance_residual(patches[i], reference, patch_weights);
    // Γ_m is half the band's mean residual over its first learning frames, then fixed: each band
    // is judged against its own usual residual, because the bands' descriptors differ (three
    // colour histograms and gradients against grey and gradients) and so do their residuals on
    // clean frames. A clean band's frame-to-frame residual is its floor, so that a still scene's
    // near-zero residual does not make every later change look like a fault.
    if (calibrating) usual_[i] += (residual - usual_[i]) / static_cast<Real>(learned_);
    const Real gamma = std::max(static_cast<Real>(params_.clean_residual), usual_[i]) / 2;
    r_[i] = 2 * gamma / (residual + 2 * gamma);
    // A band learns its appearance only while it reconstructs within twice its usual residual: a
    // faulty band's frames would otherwise become the appearance it is measured against, and its
    // weight would climb back while the fault lasts.
    if (r_[i] >= Real{0.5f}) last_[i] = patches[i];
  }
}

}  // namespace rgbt::sgt
