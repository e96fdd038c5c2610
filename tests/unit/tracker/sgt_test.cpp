// SGT's parts and behaviour: the graph model's ADMM, the budget, determinism, edge boxes,
// degenerate frames, a blind modality and the known infrared offset.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "eval/metrics.h"
#include "eval/sequence_images.h"
#include "eval/synthetic_sequence.h"
#include "tests/unit/test_data.h"
#include "tracker/sgt/graph_model.h"
#include "tracker/sgt/modality_weights.h"
#include "tracker/sgt/region_features.h"
#include "tracker/sgt/sgt_tracker.h"

namespace rgbt::sgt {
namespace {

struct Sequence {
  std::vector<FrameSet> frames;
  eval::SequenceTruth truth;
};

Sequence load(const std::filesystem::path& folder) {
  Sequence sequence;
  const eval::SequenceFiles files = eval::find_sequence_files(folder);
  for (std::size_t i = 0; i < files.frames(); ++i)
    sequence.frames.push_back(eval::decode_frame(files, i));
  eval::Protocol protocol = eval::Protocol::rgbt234;
  sequence.truth = *eval::load_sequence_truth(folder, protocol);
  return sequence;
}

Sequence synthetic(eval::SyntheticSequenceSpec spec = {}) {
  const std::filesystem::path folder =
      test::scratch_folder() / ("synthetic-" + std::to_string(spec.infrared_dx));
  eval::write_synthetic_sequence(folder, spec);
  return load(folder);
}

std::vector<Box> run(SgtTracker& tracker, const Sequence& s, std::size_t first = 0) {
  std::vector<Box> boxes = {s.truth.visible[first]};
  tracker.init(s.frames[first], s.truth.visible[first]);
  for (std::size_t i = first + 1; i < s.frames.size(); ++i)
    boxes.push_back(tracker.update(s.frames[i]).box);
  return boxes;
}

double mean_overlap(const std::vector<Box>& boxes, const eval::SequenceTruth& truth,
                    std::size_t from = 0) {
  double sum = 0.0;
  for (std::size_t i = from; i < boxes.size(); ++i)
    sum += eval::overlap_with_truth(truth, i, boxes[i]);
  return sum / static_cast<double>(boxes.size() - from);
}

// The descriptors eq. (5) sees for the first box of a sequence: its patches and the ring around.
std::array<FeatureMatrix, max_modalities> node_features(const Sequence& s) {
  std::array<FeatureMatrix, max_modalities> x;
  const Box& b = s.truth.visible[0];
  const double k = 32.0 / std::min(b.w, b.h);
  RegionGeometry g{b.x - 1.0 - b.w / 2, b.y - 1.0 - b.h / 2, k, static_cast<int>(2 * b.w * k),
                   static_cast<int>(2 * b.h * k)};
  const std::array<const cv::Mat*, 2> images = {&s.frames[0].visible, &s.frames[0].infrared};
  for (int m = 0; m < 2; ++m) {
    RegionFeatures region(m == 0 ? 3 : 1, 320);
    region.build(*images[m], g, 0, 0);
    std::vector<float> raw(static_cast<std::size_t>(region.bins_per_patch() * node_count));
    region.describe_with_surround({b.w * k / 2, b.h * k / 2, b.w * k, b.h * k}, raw.data());
    x[m].resize(region.bins_per_patch(), node_count);
    for (int i = 0; i < node_count; ++i) {
      for (int j = 0; j < region.bins_per_patch(); ++j)
        x[m](j, i) = raw[i * region.bins_per_patch() + j];
    }
  }
  return x;
}

// 1 on the shrunk box's patches, the inner 6 × 6 of the 10 × 10 nodes' inner 8 × 8.
NodeVector shrunk_box_seeds() {
  NodeVector q = NodeVector::Zero();
  for (int y = 2; y < 8; ++y) {
    for (int x = 2; x < 8; ++x) q(y * surround_per_side + x) = 1.0f;
  }
  return q;
}

TEST(GraphModel, ObjectiveFallsAndConstraintsHold) {
  RGBT_REQUIRE_SHARED_DATA(tno, "tno");
  for (const char* name : {"tno_duine", "tno_tree"}) {
    const Sequence s = load(tno / name);
    SgtParams params;
    params.admm_iterations = 12;
    GraphModel model(params);
    model.record_objective(true);
    model.solve(2, node_features(s), shrunk_box_seeds(), {1.0f, 0.5f});
    // ADMM on this non-convex model is not a descent method: as μ grows, Z is held to its copy J
    // with diag J = 0 and the fit gets worse. The objective still ends below where it started.
    const auto& f = model.objective();
    EXPECT_LT(f[model.iterations() - 1], f[0]) << name;
    const NodeMatrix& a = model.affinity();
    EXPECT_GE(a.minCoeff(), 0.0f) << name;
    for (int j = 0; j < node_count; ++j) {
      EXPECT_NEAR(a.col(j).sum(), 1.0f, 1e-4f) << name << " column " << j;
      EXPECT_EQ(a(j, j), 0.0f);
    }
    EXPECT_TRUE(model.patch_weights().allFinite());
    // The seeds pull the shrunk box's patches above the ring's.
    const NodeVector q = shrunk_box_seeds();
    const NodeVector& s_hat = model.patch_weights();
    EXPECT_GT(s_hat.dot(q) / q.sum(), s_hat.dot(NodeVector::Ones() - q) / (node_count - q.sum()))
        << name;
  }
}

TEST(Sgt, FollowsTheGeneratedTargetThroughLowLightAndOcclusion) {
  const Sequence s = synthetic();
  SgtTracker tracker;
  EXPECT_GT(mean_overlap(run(tracker, s), s.truth), 0.6);
}

TEST(Sgt, GivesIdenticalBoxesRunToRun) {
  const Sequence s = synthetic();
  SgtTracker first;
  SgtTracker second;
  const std::vector<Box> a = run(first, s);
  const std::vector<Box> b = run(second, s);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << "frame " << i;
  // Re-initialising forgets the past: a second run on the same tracker repeats the first.
  const std::vector<Box> again = run(first, s);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], again[i]) << "frame " << i;
}

TEST(Sgt, DrivesACoveredLensDownAndTracksOnTheOtherModality) {
  Sequence s = synthetic();
  for (std::size_t i = 30; i < s.frames.size(); ++i) s.frames[i].visible.setTo(cv::Scalar::all(3));
  SgtTracker tracker;
  tracker.init(s.frames[0], s.truth.visible[0]);
  std::vector<Box> boxes = {s.truth.visible[0]};
  for (std::size_t i = 1; i < s.frames.size(); ++i) {
    boxes.push_back(tracker.update(s.frames[i]).box);
    if (i == 29) {
      EXPECT_GT(tracker.modality_weight(0), 0.1);
    }
  }
  EXPECT_EQ(tracker.modality_weight(0), 0.0);
  EXPECT_GT(tracker.modality_weight(1), 0.1);
  EXPECT_GT(mean_overlap(boxes, s.truth, 30), 0.5);
}

// The generated scene is dark in the visible band over frames 40-79 and occluded over 81-87:
// the thermal camera saturates after those, when the visible one can carry the track alone.
TEST(Sgt, DrivesASaturatedThermalCameraDown) {
  Sequence s = synthetic();
  for (std::size_t i = 88; i < s.frames.size(); ++i)
    s.frames[i].infrared.setTo(cv::Scalar::all(255));
  SgtTracker tracker;
  const std::vector<Box> boxes = run(tracker, s);
  EXPECT_EQ(tracker.modality_weight(1), 0.0);
  EXPECT_GT(tracker.modality_weight(0), 0.1);
  EXPECT_GT(mean_overlap(boxes, s.truth, 88), 0.5);
}

// The box patches ModalityWeights sees, as unit columns, at the true box of frame i.
std::array<BoxPatches, max_modalities> true_box_patches(const Sequence& s, std::size_t i) {
  std::array<BoxPatches, max_modalities> patches;
  const Box& b = s.truth.visible[i];
  const double k = 32.0 / std::min(b.w, b.h);
  const RegionGeometry g{b.x - 1.0 - b.w / 2, b.y - 1.0 - b.h / 2, k,
                         std::min(320, static_cast<int>(2 * b.w * k)),
                         std::min(320, static_cast<int>(2 * b.h * k))};
  const std::array<const cv::Mat*, 2> images = {&s.frames[i].visible, &s.frames[i].infrared};
  for (int m = 0; m < 2; ++m) {
    RegionFeatures region(m == 0 ? 3 : 1, 320);
    region.build(*images[static_cast<std::size_t>(m)], g, 0, 0);
    std::vector<float> raw(static_cast<std::size_t>(region.descriptor_size()));
    region.describe({b.w * k / 2, b.h * k / 2, b.w * k, b.h * k}, raw.data());
    BoxPatches& p = patches[static_cast<std::size_t>(m)];
    p = Eigen::Map<const BoxPatches>(raw.data(), region.bins_per_patch(), patch_count);
    for (int c = 0; c < patch_count; ++c) p.col(c) /= std::max(p.col(c).norm(), 1e-6f);
  }
  return patches;
}

// The real TNO pairs, the CCD band replaced by noise from frame 6, weighed at the true box (so
// that the track's own drift plays no part; sgt_weights_test.cpp tracks rendered frames end to
// end): on every frame of the fault the noisy band weighs less than the thermal one and under ¾
// of its own weight before the fault. TNO's thermal band with noise is not caught this way: its
// small, blurred target already changes as much from frame to frame. The separability guard
// catches it (the next test; docs/sgt.md).
TEST(ModalityWeights, ANoisyCcdBandOfARealPairLosesWeight) {
  RGBT_REQUIRE_SHARED_DATA(tno, "tno");
  PatchWeights all{};
  all.fill(1.0f);
  constexpr std::size_t fault = 5;
  for (const char* name : {"tno_duine", "tno_tree"}) {
    Sequence s = load(tno / name);
    for (std::size_t i = fault; i < s.frames.size(); ++i)
      cv::RNG(static_cast<std::uint64_t>(i)).fill(s.frames[i].visible, cv::RNG::UNIFORM, 0, 256);
    ModalityWeights weights{SgtParams{}};
    weights.reset(2, true_box_patches(s, 0));
    Real before = 0;
    for (std::size_t i = 1; i < s.frames.size(); ++i) {
      const std::array<BoxPatches, max_modalities> patches = true_box_patches(s, i);
      weights.learn(patches, all);
      const Real ccd = weights.weight(0);
      if (i < fault) {
        before += ccd / static_cast<Real>(fault - 1);
        continue;
      }
      EXPECT_LT(ccd, weights.weight(1)) << name << " frame " << i + 1;
      EXPECT_LT(ccd, 0.75f * before) << name << " frame " << i + 1;
    }
  }
}

// The real TNO tree pairs, tracked end to end up to the camera's pan (frame 9), one band replaced
// by uniform noise from frame 3: from the frame after the fault the noisy band weighs under half
// the other, and the box stays on the person. Before the separability guard the noisy thermal
// band kept 0.35 against the CCD's 0.52–0.72, as much as a clean one.
TEST(Sgt, ANoisyBandOfARealPairLosesWeightAndTheTrackFollowsTheOther) {
  RGBT_REQUIRE_SHARED_DATA(tree, "tno/tno_tree");
  constexpr std::size_t fault = 2;
  constexpr std::size_t pan = 9;
  for (const int noisy : {0, 1}) {
    Sequence s = load(tree);
    for (std::size_t i = fault; i < pan; ++i) {
      cv::Mat& band = noisy == 0 ? s.frames[i].visible : s.frames[i].infrared;
      cv::RNG(static_cast<std::uint64_t>(i)).fill(band, cv::RNG::UNIFORM, 0, 256);
    }
    SgtTracker tracker;
    tracker.init(s.frames[0], s.truth.visible[0]);
    double overlap = 0.0;
    for (std::size_t i = 1; i < pan; ++i) {
      const Box box = tracker.update(s.frames[i]).box;
      if (i < fault) continue;
      overlap += eval::overlap_with_truth(s.truth, i, box) / static_cast<double>(pan - fault);
      if (i == fault) continue;
      EXPECT_LT(tracker.modality_weight(noisy), 0.5 * tracker.modality_weight(1 - noisy))
          << "band " << noisy << " noisy, frame " << i + 1;
    }
    EXPECT_GT(overlap, 0.5) << "band " << noisy << " noisy";
  }
}

TEST(Sgt, RunsOnOneModality) {
  const Sequence s = synthetic();
  Sequence thermal = s;
  for (FrameSet& f : thermal.frames) f.visible = cv::Mat();
  SgtTracker on_thermal;
  EXPECT_GT(mean_overlap(run(on_thermal, thermal), s.truth), 0.5);
  EXPECT_EQ(on_thermal.modality_weight(0), 0.0);
  // Visible alone, before the scene darkens.
  Sequence visible = s;
  visible.frames.resize(36);
  for (FrameSet& f : visible.frames) f.infrared = cv::Mat();
  SgtTracker on_visible;
  EXPECT_GT(mean_overlap(run(on_visible, visible), s.truth), 0.5);
  EXPECT_EQ(on_visible.modality_weight(1), 0.0);
}

TEST(Sgt, AKnownInfraredOffsetSamplesTheThermalImageWhereTheTargetIs) {
  const Sequence s = synthetic();
  const cv::Mat& thermal = s.frames[0].infrared;
  cv::Mat shifted;
  const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, 14, 0, 1, -9);
  cv::warpAffine(thermal, shifted, shift, thermal.size(), cv::INTER_NEAREST, cv::BORDER_REPLICATE);
  const RegionGeometry g{100, 60, 1.5, 150, 150};
  RegionFeatures reference(1, 320);
  RegionFeatures compensated(1, 320);
  reference.build(thermal, g, 0, 0);
  compensated.build(shifted, g, 14, -9);
  std::vector<float> a(static_cast<std::size_t>(reference.descriptor_size()));
  std::vector<float> b(a.size());
  reference.describe({30, 30, 60, 80}, a.data());
  compensated.describe({30, 30, 60, 80}, b.data());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_NEAR(a[i], b[i], 1e-4f) << i;
}

FrameSet flat_frames(const cv::Scalar& value, int cols = 320, int rows = 240) {
  return {cv::Mat(rows, cols, CV_8UC3, value), cv::Mat(rows, cols, CV_8UC1, value)};
}

FrameSet noise_frames(unsigned seed) {
  FrameSet f = flat_frames(cv::Scalar::all(0));
  cv::RNG rng(seed);
  rng.fill(f.visible, cv::RNG::UNIFORM, 0, 256);
  rng.fill(f.infrared, cv::RNG::UNIFORM, 0, 256);
  return f;
}

TEST(Sgt, StaysFiniteOnBlackWhiteAndNoiseFrames) {
  for (const Box start :
       {Box{1, 1, 20, 30}, Box{300, 220, 21, 21}, Box{150, 100, 8, 8}, Box{10, 10, 200, 180}}) {
    SgtTracker tracker;
    tracker.init(noise_frames(1), start);
    const std::vector<FrameSet> inputs = {flat_frames(cv::Scalar::all(0)),
                                          flat_frames(cv::Scalar::all(255)), noise_frames(2),
                                          noise_frames(3), flat_frames(cv::Scalar::all(0))};
    for (const FrameSet& frame : inputs) {
      const TrackResult r = tracker.update(frame);
      EXPECT_TRUE(is_finite(r.box)) << start.x << "," << start.y;
      EXPECT_TRUE(std::isfinite(r.confidence));
      EXPECT_GT(r.box.w, 0.0);
      EXPECT_GT(r.box.h, 0.0);
    }
  }
}

TEST(Sgt, TracksBoxesAtTheEdgeTinyAndLarge) {
  RGBT_REQUIRE_SHARED_DATA(car, "sequences/vot15_car1");
  const Sequence s = load(car);
  const cv::Size size = s.frames[0].visible.size();
  for (const Box start : {Box{1, 1, 40, 30}, Box{size.width - 40.0, size.height - 30.0, 40, 30},
                          Box{300, 200, 8, 8}, Box{50, 40, size.width * 0.6, size.height * 0.6}}) {
    SgtTracker tracker;
    tracker.init(s.frames[0], start);
    for (std::size_t i = 1; i < 30; ++i) {
      const TrackResult r = tracker.update(s.frames[i]);
      ASSERT_TRUE(is_finite(r.box));
      EXPECT_GE(r.box.w, 4.0);
    }
  }
}

// SGT's states along a real sequence, with each frame's overlap with the truth.
struct StatesAlong {
  std::vector<TrackState> states;
  std::vector<double> overlaps;
};

StatesAlong states_along(const Sequence& s) {
  SgtTracker tracker;
  tracker.init(s.frames[0], s.truth.visible[0]);
  StatesAlong along{{TrackState::tracking}, {1.0}};
  for (std::size_t i = 1; i < s.frames.size(); ++i) {
    const TrackResult r = tracker.update(s.frames[i]);
    along.states.push_back(r.state);
    along.overlaps.push_back(overlap(r.box, s.truth.visible[i]));
  }
  return along;
}

// The box leaves the walker at frame 56 (overlap < 0.1 from frame 57): lost within 10 frames, and
// the walker tracked again (re-detected) before the end. In-sample: the loss awareness's
// thresholds were chosen on this sequence among others (docs/sgt.md).
TEST(SgtLossAwareness, OtbHuman3sDriftTurnsLostWithin10FramesAndTheWalkerIsFoundAgain) {
  RGBT_REQUIRE_SHARED_DATA(human3, "sequences/otb_human3");
  const StatesAlong along = states_along(load(human3));
  std::size_t lost_at = 0;
  for (std::size_t i = 56; i < along.states.size() && lost_at == 0; ++i)
    if (along.states[i] == TrackState::lost) lost_at = i;
  EXPECT_GT(lost_at, 0u);
  EXPECT_LE(lost_at, 55u + 10u);
  std::size_t back_on_it = 0;
  for (std::size_t i = lost_at; i < along.states.size(); ++i)
    back_on_it += along.states[i] == TrackState::tracking && along.overlaps[i] > 0.5;
  EXPECT_GT(back_on_it, 100u) << "of " << along.states.size() - lost_at << " frames after the loss";
}

// The surfer's look changes until SGT loses him (frames 36 on); a lost target is taken back only
// at the reacquire line, so no box off the surfer (overlap < 0.1) is ever called tracked. With
// the line at the trust line, frame 61 was.
TEST(SgtLossAwareness, OnDtb70Surfing06NoBoxOffTheSurferIsCalledTracked) {
  RGBT_REQUIRE_SHARED_DATA(surfing, "sequences/dtb70_surfing06");
  const StatesAlong along = states_along(load(surfing));
  for (std::size_t i = 1; i < along.states.size(); ++i)
    if (along.overlaps[i] < 0.1) {
      EXPECT_NE(along.states[i], TrackState::tracking) << "frame " << i + 1;
    }
}

TEST(Sgt, RefusesFramesOfTheWrongTypeAndEmptyBoxes) {
  SgtTracker tracker;
  FrameSet wrong{cv::Mat(100, 100, CV_8UC1, cv::Scalar(0)), cv::Mat()};
  EXPECT_THROW(tracker.init(wrong, {10, 10, 20, 20}), std::invalid_argument);
  EXPECT_THROW(tracker.init(flat_frames(cv::Scalar::all(9)), {10, 10, 0, 20}),
               std::invalid_argument);
  EXPECT_THROW(tracker.init(FrameSet{}, {10, 10, 20, 20}), std::invalid_argument);
}

}  // namespace
}  // namespace rgbt::sgt
