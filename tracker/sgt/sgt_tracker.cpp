// SGT's frame step: regions, translation search, scale pyramid, confidence-gated learning of the
// structured SVM and of the patch and modality weights.
#include "tracker/sgt/sgt_tracker.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace rgbt::sgt {
namespace {

// Descriptors as Eigen arrays, so their products and sums run in SIMD registers.
using Descriptor = Eigen::Map<Eigen::ArrayXf>;
using ConstDescriptor = Eigen::Map<const Eigen::ArrayXf>;

constexpr int visible = 0;
constexpr int infrared = 1;
constexpr std::array<int, max_modalities> colour_channels = {3, 1};
constexpr int coarse_grid = 16;       // translation candidates per side on the coarse level
constexpr int refine_levels = 4;      // 3 × 3 refinements, each at half the previous step
constexpr int sample_radii = 5;       // training samples: rings around the target…
constexpr int sample_angles = 16;     // …of this many boxes each, plus the target itself
constexpr double minimum_side = 4.0;  // frame pixels: smaller boxes have no patches left

double iou(const RegionBox& a, const RegionBox& b) {
  const double w = std::max(0.0, std::min(a.x + a.w, b.x + b.w) - std::max(a.x, b.x));
  const double h = std::max(0.0, std::min(a.y + a.h, b.y + b.h) - std::max(a.y, b.y));
  const double inter = w * h;
  return inter / (a.w * a.h + b.w * b.h - inter);
}

RegionBox centred(const RegionBox& box, double cx, double cy) {
  return {cx - box.w / 2.0, cy - box.h / 2.0, box.w, box.h};
}

// The graph node of the box's patch i: node (x + 1, y + 1) of the grid grown by one patch.
int node_of_patch(int i) {
  return (i / patches_per_side + 1) * surround_per_side + i % patches_per_side + 1;
}

// What share of its usual value a piece of evidence has, at most all of it.
double share(double value, double usual) {
  return usual > 0.0 ? std::clamp(value / usual, 0.0, 1.0) : 0.0;
}

// The mean patch score s of the background ring, the nodes outside the box.
double ring_mean(const NodeVector& s) {
  double sum = 0.0;
  int count = 0;
  for (int n = 0; n < node_count; ++n) {
    const int x = n % surround_per_side;
    const int y = n / surround_per_side;
    if (x > 0 && y > 0 && x < surround_per_side - 1 && y < surround_per_side - 1) continue;
    sum += s(n);
    ++count;
  }
  return sum / count;
}

// The offset of the i-th cell of square rings round a centre: 0 the centre, then ring 1's 8 cells,
// ring 2's 16, and so on, each ring clockwise from its top left corner.
std::pair<int, int> ring_cell(int i) {
  if (i == 0) return {0, 0};
  int r = 1;
  while ((2 * r + 1) * (2 * r + 1) <= i) ++r;
  const int j = i - (2 * r - 1) * (2 * r - 1);
  const int side = j / (2 * r);
  const int t = j % (2 * r);
  switch (side) {
    case 0:
      return {-r + t, -r};
    case 1:
      return {r, -r + t};
    case 2:
      return {r - t, r};
    default:
      return {-r, r - t};
  }
}

}  // namespace

SgtTracker::SgtTracker(const SgtParams& params, const SgtCapacity& capacity)
    : params_(params),
      capacity_(capacity),
      regions_{RegionFeatures(colour_channels[visible], capacity.region_side),
               RegionFeatures(colour_channels[infrared], capacity.region_side)},
      graph_(std::make_unique<GraphModel>(params)),
      modality_(std::make_unique<ModalityWeights>(params)),
      appearance_(params.keep_rate),
      state_(params.state_rule),
      scale_filter_(params.scale_filter),
      raw_(),
      psi_(),
      samples_(),
      losses_(static_cast<std::size_t>(capacity.training_samples)),
      candidates_(static_cast<std::size_t>(capacity.candidates)) {
  offset_[visible] = 0;
  offset_[infrared] = regions_[visible].descriptor_size();
  dimensions_ = regions_[visible].descriptor_size() + regions_[infrared].descriptor_size();
  raw_.assign(static_cast<std::size_t>(dimensions_), 0.0f);
  entry_weight_.assign(static_cast<std::size_t>(dimensions_), 0.0f);
  folded_.assign(static_cast<std::size_t>(dimensions_), 0.0f);
  kept_classifier_.assign(static_cast<std::size_t>(dimensions_), 0.0f);
  psi_.assign(static_cast<std::size_t>(dimensions_), 0.0f);
  samples_.assign(static_cast<std::size_t>(dimensions_) * capacity.training_samples, 0.0f);
  svm_ = std::make_unique<StructuredSvm>(dimensions_, capacity, params);
  surround_raw_.assign(
      static_cast<std::size_t>(node_count) * RegionFeatures::max_bins * max_modalities, 0.0f);
  // Seeds over the nodes: 1 for the shrunk box's patches (the box's inner 6 × 6), 0 for the
  // background ring around the box, and the box's own ring in between (docs/sgt.md).
  for (int py = 0; py < surround_per_side; ++py) {
    for (int px = 0; px < surround_per_side; ++px) {
      const bool shrunk =
          px > 1 && py > 1 && px < surround_per_side - 2 && py < surround_per_side - 2;
      const bool outside =
          px == 0 || py == 0 || px == surround_per_side - 1 || py == surround_per_side - 1;
      seeds_(py * surround_per_side + px) = shrunk    ? 1.0f
                                            : outside ? 0.0f
                                                      : static_cast<float>(params_.box_ring_seed);
    }
  }
}

void SgtTracker::init(const FrameSet& frames, const Box& target) {
  active_[visible] = !frames.visible.empty();
  active_[infrared] = !frames.infrared.empty();
  if (!active_[visible] && !active_[infrared])
    throw std::invalid_argument("sgt needs visible or infrared frames");
  if (active_[visible] && frames.visible.type() != CV_8UC3)
    throw std::invalid_argument("sgt: visible frames must be 8-bit BGR");
  if (active_[infrared] && frames.infrared.type() != CV_8UC1)
    throw std::invalid_argument("sgt: infrared frames must be 8-bit grey");
  if (!is_valid(target))
    throw std::invalid_argument("sgt: the initial box must be finite and not empty");
  velocity_x_ = velocity_y_ = 0.0;
  box_ = Box{target.x - 1.0, target.y - 1.0, std::max(target.w, minimum_side),
             std::max(target.h, minimum_side)};
  patch_weight_.fill(1.0f);
  reconstruction_weight_.fill(1.0);
  std::fill(raw_.begin(), raw_.end(), 0.0f);
  build_regions(frames, box_.x + box_.w / 2.0, box_.y + box_.h / 2.0);
  const RegionBox box = to_region(box_);
  // The first frame's separability is each band's own floor; take_modality_weights() below weighs
  // the bands with it.
  separate_bands(box);
  separability_at_start_ = separability_;
  describe(box, raw_.data());
  const std::array<BoxPatches, max_modalities> patches = box_patches(raw_.data());
  modality_->reset(active_count(), patches);
  appearance_.reset(active_count(), patches);
  state_.reset();
  agreement_.fill(1.0);
  usual_agreement_.fill(0.0);
  usual_separability_.fill(0.0);
  judged_ = 0;
  take_modality_weights();
  start_graph(box);
  graph_->advance(params_.admm_iterations);
  take_patch_weights();
  measure_background_agreement(box);
  svm_->reset();
  train(box);
  svm_->freeze_initial();
  std::copy_n(svm_->classifier(), dimensions_, kept_classifier_.begin());
  const cv::Mat& frame = active_[visible] ? frames.visible : frames.infrared;
  largest_side_ = std::max(frame.cols, frame.rows);
  frame_width_ = frame.cols;
  frame_height_ = frame.rows;
  searched_tile_ = false;
  tile_ = 0;
  tracked_for_ = 0;
  tracked_size_ = {box_.w, box_.h};
  last_ = {target, 1.0, TrackState::tracking};
  if (params_.discriminative_scale) scale_filter_.start(grey_planes(), box);
}

TrackResult SgtTracker::update(const FrameSet& frames) {
  // A graph solve started on an earlier frame goes on by a fixed share of its iterations.
  if (graph_->solving() && graph_->advance(params_.admm_iterations_per_frame)) take_patch_weights();
  const Box previous = box_;
  const bool tile = searches_a_tile();
  const bool lost = state_.state() == TrackState::lost;
  // Lost, the search between tiles stays over the frame: on nothing, it wandered off it.
  const Box predicted = tile ? next_tile()
                        : lost
                            ? inside_frame(box_)
                            : Box{box_.x + params_.motion_prediction * velocity_x_,
                                  box_.y + params_.motion_prediction * velocity_y_, box_.w, box_.h};
  build_regions(frames, predicted.x + predicted.w / 2.0, predicted.y + predicted.h / 2.0);
  // Lost, the search uses the classifier of the last frame the appearance was kept from: the SVM
  // goes on learning while the target is only doubted, and on the leaves scene it learned the
  // wall the walker went behind, scoring the walker's box 0.03–0.13 against 0.35–0.50 elsewhere
  // in the tile, where the kept appearance judged it 1.00.
  fold_classifier(lost ? kept_classifier_.data() : svm_->classifier());
  const Candidate found = search_translation(to_region(predicted));
  // Lost, the box keeps the target's last size: a scale searched on the background shrank it to a
  // few pixels, and the tiles with it.
  const Candidate best = lost                           ? found
                         : params_.discriminative_scale ? resize(found)
                                                        : search_scale(found);
  const std::array<double, max_modalities> kept_separability = separability_;
  separate_bands(best.box);
  describe(best.box, raw_.data());
  weigh(raw_.data(), psi_.data());
  const float score_ratio = svm_->confidence(psi_.data());
  box_ = to_frame(best.box);
  const std::array<BoxPatches, max_modalities> patches = box_patches(raw_.data());
  const double confidence = judge(patches);
  // A tile that shows nothing as like the target as a re-acquisition needs leaves the box, the
  // state and the bands' weighting where they were. Moving the search to any tile better than the
  // box, to be confirmed there, took otb_human3's search to backgrounds of up to 0.72 while lost
  // (with the classifier that had learned them), and the AUC of its confidence fell from 0.98 to
  // 0.77 (in-sample).
  if (tile && confidence < params_.state_rule.reacquire) {
    box_ = previous;
    separability_ = kept_separability;
    learned_last_frame_ = false;
    return last_;
  }
  const TrackState state = state_.next(confidence);
  if (state == TrackState::lost && last_.state != TrackState::lost) start_search();
  if (state == TrackState::tracking) tracked_size_ = {box_.w, box_.h};
  // A frame teaches the search's model only above the doubt line and the paper's θ, and never
  // once the target is lost, so that the model that re-detects it stays clean; the appearance
  // that judges it learns only from tracked frames it trusts more (docs/sgt.md,
  // "Confidence, states and re-detection").
  learned_last_frame_ = !params_.confidence_gate ||
                        (state != TrackState::lost && confidence >= params_.state_rule.doubt &&
                         score_ratio > params_.theta);
  // A displacement found on a frame the model did not trust is not the target's motion; one on a
  // frame only doubted still is (uav_wakeboard3's rider outran the window at frame 74 without it).
  // A tile's jump is not the target's motion either.
  const bool trusted = !tile && state != TrackState::lost && score_ratio > params_.theta;
  velocity_x_ = trusted ? (box_.x + box_.w / 2.0) - (previous.x + previous.w / 2.0) : 0.0;
  velocity_y_ = trusted ? (box_.y + box_.h / 2.0) - (previous.y + previous.h / 2.0) : 0.0;
  if (learned_last_frame_) learn(best.box, patches);
  tracked_for_ = state == TrackState::tracking ? tracked_for_ + 1 : 0;
  if (keeps(confidence)) keep(patches);
  last_ = {Box{box_.x + 1.0, box_.y + 1.0, box_.w, box_.h}, confidence, state};
  return last_;
}

// Lost, every other frame is a tile's.
bool SgtTracker::searches_a_tile() {
  searched_tile_ = params_.redetect && state_.state() == TrackState::lost && !searched_tile_;
  return searched_tile_;
}

// The box moved so that its centre is over the frame.
Box SgtTracker::inside_frame(const Box& box) const {
  const double cx = std::clamp(centre_x(box), 0.0, static_cast<double>(frame_width_));
  const double cy = std::clamp(centre_y(box), 0.0, static_cast<double>(frame_height_));
  return {cx - box.w / 2.0, cy - box.h / 2.0, box.w, box.h};
}

// The target just lost: the search of the tiles starts round where the box is, and the box takes
// back the size the target had when last tracked (a doubted box's scale is the background's: on
// the simulated rig's leaves scene a box grown on a window then lay half over the walker when it
// came back, below the re-acquisition line).
void SgtTracker::start_search() {
  lost_at_x_ = centre_x(box_);
  lost_at_y_ = centre_y(box_);
  tile_ = 0;
  const auto [w, h] = tracked_size_;
  box_ = Box{lost_at_x_ - w / 2.0, lost_at_y_ - h / 2.0, w, h};
}

// Whether a frame moves the kept appearance: only after `keep_after_frames` tracked in a row (a
// target just taken back is not yet trusted with it), and at `keep_confidence`, or with the box
// standing out at least as usual in some band (a target whose look changes, which the appearance
// has to follow: dtb70_surfing06's surfer turning).
bool SgtTracker::keeps(double confidence) const {
  return tracked_for_ >= params_.keep_after_frames &&
         (confidence >= params_.keep_confidence || standing_out_ >= 1.0);
}

// The frame cut into tiles one search window wide; the box's size, centred on the next tile, in
// rings round the tile where the target was lost (where it most often comes back: from behind
// the occluder it went behind, or at the edge it left by), the nearest ring first.
Box SgtTracker::next_tile() {
  const double window = 2.0 * std::sqrt(box_.w * box_.h);
  const int across = std::max(1, static_cast<int>(std::ceil(frame_width_ / window)));
  const int down = std::max(1, static_cast<int>(std::ceil(frame_height_ / window)));
  const int origin_x =
      std::clamp(static_cast<int>(lost_at_x_ / frame_width_ * across), 0, across - 1);
  const int origin_y = std::clamp(static_cast<int>(lost_at_y_ / frame_height_ * down), 0, down - 1);
  const int rings = std::max(across, down);
  const int cells = (2 * rings + 1) * (2 * rings + 1);
  for (;;) {
    tile_ %= cells;
    const auto [dx, dy] = ring_cell(tile_++);
    const int x = origin_x + dx;
    const int y = origin_y + dy;
    if (x < 0 || y < 0 || x >= across || y >= down) continue;
    const double cx = (x + 0.5) * frame_width_ / across;
    const double cy = (y + 0.5) * frame_height_ / down;
    return {cx - box_.w / 2.0, cy - box_.h / 2.0, box_.w, box_.h};
  }
}

// The confidence, from two pieces of evidence, each as a share of what is usual for it in each
// band on tracking frames (the mean over the first `usual_frames` after the given box, then
// followed slowly by trusted ones): the box's agreement with the kept appearance, counted from the
// agreement the background next to the given box had (0 there, 1 at the usual), and how far it
// stands out from its surround (the band's separability: the distance between the box's patches
// and the ring round it), in the band where it stands out best. The agreement is the least of the
// bands in which the box stands out (`band_sees_box`), or, where it stands out in none, their mean
// as the search weighs them. A box drifted onto the background fails the first; one on a flat
// stretch that happens to match a textureless band (a thermal target of one temperature) fails
// the second; a band that loses the target for a while (a thermal crossover) or has no picture
// this frame is made up for by the other (docs/sgt.md, "Confidence, states and re-detection").
double SgtTracker::judge(const std::array<BoxPatches, max_modalities>& patches) {
  agreement_ = agreement_by_band(patches);
  if (judged_ < params_.usual_frames) {
    ++judged_;
    for (std::size_t m = 0; m < max_modalities; ++m) {
      usual_agreement_[m] += (agreement_[m] - usual_agreement_[m]) / judged_;
      usual_separability_[m] += (separability_[m] - usual_separability_[m]) / judged_;
    }
  }
  double agreeing = 0.0;
  double weight_sum = 0.0;
  double standing_out = 0.0;
  double least_where_apart = 1.0;
  bool apart_somewhere = false;
  for (std::size_t m = 0; m < max_modalities; ++m) {
    if (!active_[m] || contrast_[m] <= 0.0) continue;  // no picture in this band this frame
    const double agrees = share(agreement_[m] - background_agreement_[m],
                                usual_agreement_[m] - background_agreement_[m]);
    const double apart = share(separability_[m], usual_separability_[m]);
    agreeing += effective_weight_[m] * agrees;
    weight_sum += effective_weight_[m];
    standing_out = std::max(standing_out, apart);
    if (apart >= params_.band_sees_box) {
      least_where_apart = std::min(least_where_apart, agrees);
      apart_somewhere = true;
    }
  }
  standing_out_ = standing_out;
  if (weight_sum <= 0.0) return 0.0;
  return (apart_somewhere ? least_where_apart : agreeing / weight_sum) * standing_out;
}

// The kept appearance's agreement with a box's patches (packed as box_patches() packs the active
// bands), per band; 0 for a band the sequence does not have.
std::array<double, max_modalities> SgtTracker::agreement_by_band(
    const std::array<BoxPatches, max_modalities>& patches) const {
  const std::array<double, max_modalities> packed = appearance_.agreement(patches, patch_weight_);
  std::array<double, max_modalities> by_band{};
  int k = 0;
  for (std::size_t m = 0; m < max_modalities; ++m)
    if (active_[m]) by_band[m] = packed[static_cast<std::size_t>(k++)];
  return by_band;
}

// Per band, the mean agreement with the first frame's appearance of the 8 boxes one box away from
// the given one: what agreement the background next to the target has.
void SgtTracker::measure_background_agreement(const RegionBox& box) {
  background_agreement_.fill(0.0);
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      if (dx == 0 && dy == 0) continue;
      describe({box.x + dx * box.w, box.y + dy * box.h, box.w, box.h}, raw_.data());
      const std::array<double, max_modalities> agreement =
          agreement_by_band(box_patches(raw_.data()));
      for (std::size_t m = 0; m < max_modalities; ++m)
        background_agreement_[m] += agreement[m] / 8.0;
    }
  }
}

// A learning frame teaches the search's model: the SVM, the scale filter and the bands' weights,
// and starts a graph solve unless one is under way.
void SgtTracker::learn(const RegionBox& box,
                       const std::array<BoxPatches, max_modalities>& patches) {
  // The SVM learns from Ψs weighted as the search's were (the paper's r_{t−1}, ŝ_{t−1}), and
  // then the bands are judged. Judged first, the SVM trained with this frame's r and a growing
  // target's box lost its size under the scale filter (0.73× the target instead of 1×).
  // Judged on every frame, not only learning ones, the tuning set's MSR fell from 0.825 to
  // 0.801 (in-sample, docs/sgt.md).
  train(box);
  if (params_.discriminative_scale) scale_filter_.learn(grey_planes(), box);
  modality_->learn(patches, patch_weight_);
  take_modality_weights();
  if (!graph_->solving()) start_graph(box);
}

// A trusted frame moves the kept appearance and what is usual for the evidence in each band that
// has a picture.
void SgtTracker::keep(const std::array<BoxPatches, max_modalities>& patches) {
  appearance_.keep(patches);
  std::copy_n(svm_->classifier(), dimensions_, kept_classifier_.begin());
  if (judged_ < params_.usual_frames) return;
  const double rate = params_.usual_agreement_rate;
  for (std::size_t m = 0; m < max_modalities; ++m) {
    if (contrast_[m] <= 0.0) continue;
    usual_agreement_[m] += rate * (agreement_[m] - usual_agreement_[m]);
    usual_separability_[m] += rate * (separability_[m] - usual_separability_[m]);
  }
}

std::optional<LearnedWeights> SgtTracker::learned_weights() const {
  return LearnedWeights{{effective_weight_[visible], effective_weight_[infrared]}, patch_weight_};
}

// The region is centred on the last position, scaled so the box's shorter side is 32 px (or
// its longer one at most 128), and holds the search window, the largest scale and the training
// rings.
void SgtTracker::build_regions(const FrameSet& frames, double centre_x, double centre_y) {
  const double k = std::min(params_.box_short_side / std::min(box_.w, box_.h),
                            params_.box_long_side_max / std::max(box_.w, box_.h));
  const double w = k * box_.w;
  const double h = k * box_.h;
  const double window = 2.0 * std::sqrt(w * h);
  const double radius = params_.sample_radius * std::min(w, h);
  const double largest = std::pow(params_.scale_step, (params_.scales - 1) / 2);
  const double half_w = window / 2.0 + largest * w / 2.0 + radius + 2.0;
  const double half_h = window / 2.0 + largest * h / 2.0 + radius + 2.0;
  geometry_.scale = k;
  geometry_.width = std::min(capacity_.region_side, static_cast<int>(std::ceil(2.0 * half_w)));
  geometry_.height = std::min(capacity_.region_side, static_cast<int>(std::ceil(2.0 * half_h)));
  geometry_.origin_x = centre_x - geometry_.width / (2.0 * k);
  geometry_.origin_y = centre_y - geometry_.height / (2.0 * k);
  const std::array<const cv::Mat*, max_modalities> images = {&frames.visible, &frames.infrared};
  const std::array<double, max_modalities> dx = {0.0, params_.infrared_dx};
  const std::array<double, max_modalities> dy = {0.0, params_.infrared_dy};
  for (std::size_t m = 0; m < max_modalities; ++m) {
    // A camera that stops delivering mid-sequence counts as blind.
    contrast_[m] = active_[m] && !images[m]->empty()
                       ? regions_[m].build(*images[m], geometry_, dx[m], dy[m])
                       : 0.0;
  }
  weigh_modalities();
}

// Each band's separability at the box found in this frame, for its learning and the next
// search. Measured where the box was expected instead, a band that lost the target by a jump
// (tno_duine's missing frames) was taken for a blind one, and the track went to the other band.
void SgtTracker::separate_bands(const RegionBox& box) {
  for (std::size_t m = 0; m < max_modalities; ++m)
    separability_[m] = contrast_[m] > 0.0 ? separability(m, box) : 0.0;
  weigh_modalities();
}

// The squared distance between the mean unit patch histograms of the shrunk box (seeds 1) and of
// the background ring outside the box (seeds 0): near 0 when the band shows no target, as noise,
// a lens cap or a target gone cold do.
double SgtTracker::separability(std::size_t m, const RegionBox& box) {
  using Histogram = Eigen::Matrix<Real, Eigen::Dynamic, 1, Eigen::ColMajor, max_feature_rows, 1>;
  float* raw = surround_raw_.data() + m * node_count * RegionFeatures::max_bins;
  regions_[m].describe_with_surround(box, raw);
  const int rows = regions_[m].bins_per_patch();
  const Eigen::Map<const FeatureMatrix> nodes(raw, rows, node_count);
  Histogram core = Histogram::Zero(rows);
  Histogram ring = Histogram::Zero(rows);
  for (int n = 0; n < node_count; ++n) {
    const Real norm = nodes.col(n).norm();
    if (norm <= 0) continue;
    if (seeds_(n) == 1.0f) core += nodes.col(n) / norm;
    if (seeds_(n) == 0.0f) ring += nodes.col(n) / norm;
  }
  const Real core_norm = core.norm();
  const Real ring_norm = ring.norm();
  if (core_norm <= 0 || ring_norm <= 0) return 0.0;
  return (core / core_norm - ring / ring_norm).squaredNorm();
}

// r^m, scaled down to 0 as the region's contrast falls from the blind threshold to half of it
// and in proportion as the band's separability falls below `separable_distance`; then the weight
// r^m ŝ_i of every descriptor entry.
void SgtTracker::weigh_modalities() {
  const double blind = params_.blind_contrast;
  for (std::size_t m = 0; m < max_modalities; ++m) {
    const double lit = std::clamp((contrast_[m] - blind / 2.0) / (blind / 2.0), 0.0, 1.0);
    // A band is judged against the separability it had on the first frame, where the box is
    // given: one that never showed the target apart (tno_duine's CCD before the person comes
    // into view) is left to the reconstruction rule.
    const double floor = std::min(params_.separable_distance, separability_at_start_[m] / 2.0);
    const double separable = floor > 0.0 ? std::min(1.0, separability_[m] / floor) : 1.0;
    effective_weight_[m] = active_[m] ? reconstruction_weight_[m] * lit * separable : 0.0;
    const int bins_m = regions_[m].bins_per_patch();
    for (int i = 0; i < patch_count; ++i) {
      const float weight =
          static_cast<float>(effective_weight_[m]) * patch_weight_[static_cast<std::size_t>(i)];
      std::fill_n(entry_weight_.begin() + offset_[m] + i * bins_m, bins_m, weight);
    }
  }
}

void SgtTracker::describe(const RegionBox& box, float* raw) const {
  for (std::size_t m = 0; m < max_modalities; ++m) {
    if (active_[m]) regions_[m].describe(box, raw + offset_[m]);
  }
}

// Ψ = [r^m ŝ_i x^m_i], normalised so that similarities are cosines.
void SgtTracker::weigh(const float* raw, float* psi) const {
  Descriptor weighted(psi, dimensions_);
  weighted = ConstDescriptor(entry_weight_.data(), dimensions_) * ConstDescriptor(raw, dimensions_);
  const float norm2 = weighted.square().sum();
  weighted *= norm2 > 0.0f ? 1.0f / std::sqrt(norm2) : 0.0f;
}

// Eq. (7)'s classifier folded with Ψ's weights, so a candidate costs one pass over its patches.
void SgtTracker::fold_classifier(const float* h) {
  for (std::size_t d = 0; d < entry_weight_.size(); ++d) folded_[d] = h[d] * entry_weight_[d];
}

// hᵀΨ without forming Ψ: (Σ h_d w_d x_d) / ‖w ⊙ x‖.
float SgtTracker::score(const RegionBox& box) {
  describe(box, raw_.data());
  const ConstDescriptor raw(raw_.data(), dimensions_);
  const float dot = (ConstDescriptor(folded_.data(), dimensions_) * raw).sum();
  const float norm2 = (ConstDescriptor(entry_weight_.data(), dimensions_) * raw).square().sum();
  return norm2 > 0.0f ? dot / std::sqrt(norm2) : 0.0f;
}

// A coarse grid over the window of side 2√(W̄H̄), then 3 × 3 refinements at halving steps.
SgtTracker::Candidate SgtTracker::search_translation(const RegionBox& previous) {
  const double window = 2.0 * std::sqrt(previous.w * previous.h);
  const double cx = previous.x + previous.w / 2.0;
  const double cy = previous.y + previous.h / 2.0;
  Candidate best{previous, score(previous)};
  double step = window / coarse_grid;
  for (int gy = 0; gy < coarse_grid; ++gy) {
    for (int gx = 0; gx < coarse_grid; ++gx) {
      const RegionBox box = centred(previous, cx + (gx - (coarse_grid - 1) / 2.0) * step,
                                    cy + (gy - (coarse_grid - 1) / 2.0) * step);
      const float s = score(box);
      if (s > best.score) best = {box, s};
    }
  }
  for (int level = 0; level < refine_levels; ++level) {
    step /= 2.0;
    const Candidate centre = best;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const RegionBox box = centred(centre.box, centre.box.x + centre.box.w / 2.0 + dx * step,
                                      centre.box.y + centre.box.h / 2.0 + dy * step);
        const float s = score(box);
        if (s > best.score) best = {box, s};
      }
    }
  }
  return best;
}

// The paper's pyramid b = a^n, n = −(N−1)/2 … (N−1)/2, around the new centre, scored by the SVM;
// a size must beat the current one by the change's cost, and the current size wins ties
// (`sgt-pyramid`; docs/sgt.md).
SgtTracker::Candidate SgtTracker::search_scale(const Candidate& centre) {
  const auto change_cost = static_cast<float>(params_.scale_change_cost);
  const double cx = centre.box.x + centre.box.w / 2.0;
  const double cy = centre.box.y + centre.box.h / 2.0;
  const int half = (params_.scales - 1) / 2;
  Candidate best = centre;
  for (int n = -half; n <= half; ++n) {
    if (n == 0) continue;  // the centre itself, already scored
    const double b = std::pow(params_.scale_step, n);
    const RegionBox scaled = centred({0, 0, centre.box.w * b, centre.box.h * b}, cx, cy);
    if (scaled.w / geometry_.scale < minimum_side || scaled.h / geometry_.scale < minimum_side)
      continue;
    const float s = score(scaled) - change_cost * static_cast<float>(std::abs(n));
    if (s > best.score) best = {scaled, s};
  }
  return best;
}

// The size the scale filter finds around the new centre, no smaller than a patch grid needs and
// no larger than the frame, taken only where the SVM scores it at least as well as the current
// size (`scale_needs_consent`).
SgtTracker::Candidate SgtTracker::resize(const Candidate& centre) {
  const double k = geometry_.scale;
  const double smallest = minimum_side * k / std::min(centre.box.w, centre.box.h);
  const double largest = largest_side_ * k / std::max(centre.box.w, centre.box.h);
  const double factor =
      std::clamp(scale_filter_.estimate(grey_planes(), centre.box), smallest, largest);
  if (factor == 1.0) return centre;
  const double cx = centre.box.x + centre.box.w / 2.0;
  const double cy = centre.box.y + centre.box.h / 2.0;
  const RegionBox sized = centred({0, 0, centre.box.w * factor, centre.box.h * factor}, cx, cy);
  if (!params_.scale_needs_consent) return {sized, centre.score};
  const float s = score(sized);
  return s >= centre.score ? Candidate{sized, s} : centre;
}

// The bands the scale filter reads: a band without an image this frame has none.
std::array<GreyPlane, max_modalities> SgtTracker::grey_planes() const {
  std::array<GreyPlane, max_modalities> planes{};
  for (std::size_t m = 0; m < max_modalities; ++m)
    if (contrast_[m] > 0.0) planes[m] = regions_[m].grey();
  return planes;
}

// Struck's structured sample: the target and rings of shifted boxes, with loss 1 − IoU.
void SgtTracker::train(const RegionBox& box) {
  const double radius = params_.sample_radius * std::min(box.w, box.h);
  int count = 0;
  const auto add = [&](const RegionBox& sample) {
    float* psi = &samples_[static_cast<std::size_t>(count) * dimensions_];
    describe(sample, raw_.data());
    weigh(raw_.data(), psi);
    losses_[static_cast<std::size_t>(count)] = static_cast<float>(1.0 - iou(sample, box));
    ++count;
  };
  add(box);
  for (int ring = 1; ring <= sample_radii; ++ring) {
    for (int a = 0; a < sample_angles && count < capacity_.training_samples; ++a) {
      const double angle = 2.0 * std::numbers::pi * a / sample_angles;
      const double r = radius * ring / sample_radii;
      add({box.x + r * std::cos(angle), box.y + r * std::sin(angle), box.w, box.h});
    }
  }
  svm_->update(samples_.data(), losses_.data(), count);
}

int SgtTracker::active_count() const {
  return static_cast<int>(std::count(active_.begin(), active_.end(), true));
}

// The active bands' 64 box patches from a box's descriptor, as unit columns.
std::array<BoxPatches, max_modalities> SgtTracker::box_patches(const float* raw) const {
  std::array<BoxPatches, max_modalities> patches;
  int k = 0;
  for (std::size_t m = 0; m < max_modalities; ++m) {
    if (!active_[m]) continue;
    BoxPatches& p = patches[static_cast<std::size_t>(k++)];
    p = Eigen::Map<const BoxPatches>(raw + offset_[m], regions_[m].bins_per_patch(), patch_count);
    for (int i = 0; i < patch_count; ++i) p.col(i) /= std::max(p.col(i).norm(), Real{1e-6f});
  }
  return patches;
}

// r^m as the modality weights give it, or 1 in the ablation without them.
void SgtTracker::take_modality_weights() {
  int k = 0;
  for (std::size_t m = 0; m < max_modalities; ++m) {
    if (!active_[m]) continue;
    reconstruction_weight_[m] = params_.learned_modality_weights ? modality_->weight(k) : 1.0;
    ++k;
  }
  weigh_modalities();
}

// Eq. (5) on the box's patches and the background ring around them, each band's fit weighted by
// its r: solved whole on the first frame, later run a share per frame by update().
void SgtTracker::start_graph(const RegionBox& box) {
  std::array<FeatureMatrix, max_modalities> nodes;
  std::array<Real, max_modalities> r{};
  int count = 0;
  for (std::size_t m = 0; m < max_modalities; ++m) {
    if (!active_[m]) continue;
    const auto k = static_cast<std::size_t>(count++);
    float* raw = surround_raw_.data() + m * node_count * RegionFeatures::max_bins;
    regions_[m].describe_with_surround(box, raw);
    // Node-major histograms already are X^m column by column.
    nodes[k] = Eigen::Map<const FeatureMatrix>(raw, regions_[m].bins_per_patch(), node_count);
    r[k] = static_cast<Real>(reconstruction_weight_[m]);
  }
  graph_->start(count, nodes, seeds_, r);
}

// ŝ from the finished solve's s. The graph's scores put known background (the ring outside the
// box) at 0.03–0.35 rather than at its seed 0, so the paper's sigmoid of s itself gives every
// patch of a real box over 0.99 and suppresses nothing. Centred on the ring's mean, a patch the
// graph cannot tell from the surround weighs ½ and one it ranks with the shrunk box weighs 1
// (docs/sgt.md). Without the graph (an ablation) the seeds are the weights: 1 in the shrunk box,
// ½ on its ring.
void SgtTracker::take_patch_weights() {
  const NodeVector& s = graph_->patch_weights();
  const double background = ring_mean(s);
  for (int i = 0; i < patch_count; ++i) {
    const int node = node_of_patch(i);
    patch_weight_[static_cast<std::size_t>(i)] =
        params_.learned_patch_weights
            ? static_cast<float>(1.0 / (1.0 + std::exp(-params_.sigma * (s(node) - background))))
            : seeds_(node);
  }
  weigh_modalities();
}

Box SgtTracker::to_frame(const RegionBox& box) const {
  const double k = geometry_.scale;
  return Box{geometry_.origin_x + box.x / k, geometry_.origin_y + box.y / k, box.w / k, box.h / k};
}

RegionBox SgtTracker::to_region(const Box& box) const {
  const double k = geometry_.scale;
  return RegionBox{(box.x - geometry_.origin_x) * k, (box.y - geometry_.origin_y) * k, box.w * k,
                   box.h * k};
}

}  // namespace rgbt::sgt
