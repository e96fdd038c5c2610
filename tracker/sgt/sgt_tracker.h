// SGT, the RGBT234 paper's tracker, as firmware: storage sized at construction, fixed work per
// frame, no heap allocation in update(), the same boxes for the same input.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "tracker/sgt/graph_model.h"
#include "tracker/sgt/kept_appearance.h"
#include "tracker/sgt/modality_weights.h"
#include "tracker/sgt/region_features.h"
#include "tracker/sgt/scale_filter.h"
#include "tracker/sgt/sgt_params.h"
#include "tracker/sgt/structured_svm.h"
#include "tracker/tracker.h"

namespace rgbt::sgt {

static_assert(weight_grid_side == patches_per_side);

class SgtTracker final : public Tracker {
 public:
  explicit SgtTracker(const SgtParams& params = {}, const SgtCapacity& capacity = {});

  // Runs on whichever of visible and infrared the first frame carries.
  Modalities uses() const override { return {true, true}; }
  void init(const FrameSet& frames, const Box& target) override;
  TrackResult update(const FrameSet& frames) override;
  std::optional<LearnedWeights> learned_weights() const override;

  // The weight Ψ gives each modality now (r^m times the flat-image and separability guards):
  // 0 visible, 1 infrared.
  double modality_weight(int m) const { return effective_weight_[static_cast<std::size_t>(m)]; }
  const PatchWeights& patch_weights() const { return patch_weight_; }
  // Whether the last update passed the confidence gate and learned.
  bool learned_last_frame() const { return learned_last_frame_; }

 private:
  struct Candidate {
    RegionBox box;
    float score = 0.0f;
  };

  void build_regions(const FrameSet& frames, double centre_x, double centre_y);
  void separate_bands(const RegionBox& box);
  double separability(std::size_t m, const RegionBox& box);
  void weigh_modalities();
  void describe(const RegionBox& box, float* raw) const;
  void weigh(const float* raw, float* psi) const;
  void fold_classifier(const float* h);
  float score(const RegionBox& box);
  Candidate search_translation(const RegionBox& previous);
  Candidate search_scale(const Candidate& centre);
  Candidate resize(const Candidate& centre);
  std::array<GreyPlane, max_modalities> grey_planes() const;
  void train(const RegionBox& box);
  int active_count() const;
  std::array<BoxPatches, max_modalities> box_patches(const float* raw) const;
  void take_modality_weights();
  void start_graph(const RegionBox& box);
  void take_patch_weights();
  double judge(const std::array<BoxPatches, max_modalities>& patches);
  bool searches_a_tile();
  Box next_tile();
  void learn(const RegionBox& box, const std::array<BoxPatches, max_modalities>& patches);
  void keep(const std::array<BoxPatches, max_modalities>& patches);
  std::array<double, max_modalities> agreement_by_band(
      const std::array<BoxPatches, max_modalities>& patches) const;
  void measure_background_agreement(const RegionBox& box);
  void start_search();
  Box inside_frame(const Box& box) const;
  bool keeps(double confidence) const;
  Box to_frame(const RegionBox& box) const;
  RegionBox to_region(const Box& box) const;

  SgtParams params_;
  SgtCapacity capacity_;
  std::array<bool, max_modalities> active_{};
  std::array<RegionFeatures, max_modalities> regions_;
  std::array<int, max_modalities> offset_{};  // where each modality's patches start in Ψ
  int dimensions_ = 0;
  RegionGeometry geometry_;
  bool learned_last_frame_ = false;
  Box box_;                                                     // 0-based frame coordinates
  PatchWeights patch_weight_{};                                 // ŝ
  std::array<double, max_modalities> reconstruction_weight_{};  // r^m from the graph model
  std::array<double, max_modalities> effective_weight_{};
  std::array<double, max_modalities> contrast_{};
  std::array<double, max_modalities> separability_{};  // at the last box found
  std::array<double, max_modalities> separability_at_start_{};
  std::unique_ptr<GraphModel> graph_;
  std::unique_ptr<ModalityWeights> modality_;
  std::unique_ptr<StructuredSvm> svm_;
  KeptAppearance appearance_;
  TrackStateFilter state_;
  std::array<double, max_modalities> agreement_{};  // with the kept appearance, per band
  std::array<double, max_modalities> usual_agreement_{};
  std::array<double, max_modalities> background_agreement_{};  // one box away, on the first frame
  std::array<double, max_modalities> usual_separability_{};    // each band's usual separability
  double standing_out_ = 0.0;  // the best band's separability share at the last box judged
  int tracked_for_ = 0;        // frames tracked in a row
  std::pair<double, double> tracked_size_;  // the box's width and height on the last tracked frame
  int judged_ = 0;                          // frames judged since the given box, up to usual_frames
  int frame_width_ = 0;
  int frame_height_ = 0;
  bool searched_tile_ = false;  // the last frame searched a tile, not where the box was
  int tile_ = 0;                // the next tile re-detection searches, in rings round…
  double lost_at_x_ = 0.0;      // …where the box's centre was when the target was lost
  double lost_at_y_ = 0.0;
  TrackResult last_;  // the result of the last frame that searched where the box was
  ScaleFilter scale_filter_;
  double largest_side_ = 0.0;  // frame pixels: the box grows no wider or taller than the frame
  NodeVector seeds_;
  std::vector<float> raw_;              // one box's patch histograms, all modalities
  std::vector<float> surround_raw_;     // the graph's nodes' histograms, all modalities
  std::vector<float> psi_;              // one box's weighted descriptor Ψ
  std::vector<float> entry_weight_;     // r^m ŝ_i for every entry of Ψ
  std::vector<float> folded_;           // the classifier times entry_weight_
  std::vector<float> kept_classifier_;  // the SVM's classifier when the appearance was last kept
  std::vector<float> samples_;          // training Ψs
  std::vector<float> losses_;
  std::vector<Candidate> candidates_;
  double velocity_x_ = 0.0;  // the box centre's last displacement on a learning frame, frame px
  double velocity_y_ = 0.0;
};

}  // namespace rgbt::sgt
