// SGT's learned weights act: patch weights that tell the object's patches from background inside
// the box, modality weights that follow each band's quality, and a learning gate that closes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "tests/unit/tracker/rendered_scene.h"
#include "tracker/sgt/sgt_tracker.h"

namespace rgbt::sgt {
namespace {

constexpr int width = 320;
constexpr int height = 240;

// Clutter of random blobs in both bands, the same for the same seed.
FrameSet cluttered_background(std::uint64_t seed) {
  FrameSet f{cv::Mat(height, width, CV_8UC3, cv::Scalar(90, 110, 100)),
             cv::Mat(height, width, CV_8UC1, cv::Scalar(70))};
  cv::RNG rng(seed);
  for (int k = 0; k < 160; ++k) {
    const cv::Point c(rng.uniform(0, width), rng.uniform(0, height));
    const int r = rng.uniform(3, 14);
    cv::circle(f.visible, c, r,
               cv::Scalar(rng.uniform(40, 200), rng.uniform(40, 200), rng.uniform(40, 200)),
               cv::FILLED);
    cv::circle(f.infrared, c, r, cv::Scalar(rng.uniform(40, 120)), cv::FILLED);
  }
  return f;
}

// A box whose quadrant `hole` (0 top-left … 3 bottom-right) shows the background: the target
// is L-shaped, striped in the CCD and warm in the thermal band.
struct LScene {
  FrameSet frames;
  cv::Mat object;  // 255 on the target's pixels
  Box box{121, 71, 64, 96};
  cv::Rect hole;
};

LScene l_shaped(int hole, std::uint64_t seed) {
  LScene s{
      cluttered_background(seed), cv::Mat::zeros(height, width, CV_8UC1), {121, 71, 64, 96}, {}};
  const cv::Rect box(120, 70, 64, 96);
  s.object(box).setTo(255);
  s.hole = cv::Rect(box.x + (hole % 2) * box.width / 2, box.y + (hole / 2) * box.height / 2,
                    box.width / 2, box.height / 2);
  s.object(s.hole).setTo(0);
  for (int y = box.y; y < box.y + box.height; ++y) {
    for (int x = box.x; x < box.x + box.width; ++x) {
      if (s.object.at<uchar>(y, x) == 0) continue;
      const bool stripe = ((x + y) / 6) % 2 == 0;
      s.frames.visible.at<cv::Vec3b>(y, x) =
          stripe ? cv::Vec3b(30, 60, 230) : cv::Vec3b(40, 220, 240);
      s.frames.infrared.at<uchar>(y, x) = static_cast<uchar>(stripe ? 210 : 185);
    }
  }
  return s;
}

// The fraction of each of the box's 8 × 8 patches that is object.
std::array<double, patch_count> object_fraction(const cv::Mat& object, const Box& b) {
  std::array<double, patch_count> f{};
  const int pw = static_cast<int>(b.w) / patches_per_side;
  const int ph = static_cast<int>(b.h) / patches_per_side;
  for (int i = 0; i < patch_count; ++i) {
    const cv::Rect patch(static_cast<int>(b.x) - 1 + (i % patches_per_side) * pw,
                         static_cast<int>(b.y) - 1 + (i / patches_per_side) * ph, pw, ph);
    f[static_cast<std::size_t>(i)] = cv::mean(object(patch))[0] / 255.0;
  }
  return f;
}

// The probability that a patch over half object weighs more than one under half, ties half.
template <typename Weights>
double auc(const Weights& weight, const std::array<double, patch_count>& fraction) {
  double wins = 0.0;
  int pairs = 0;
  for (std::size_t i = 0; i < fraction.size(); ++i) {
    for (std::size_t j = 0; j < fraction.size(); ++j) {
      if (fraction[i] <= 0.5 || fraction[j] >= 0.5) continue;
      wins += weight[i] > weight[j] ? 1.0 : weight[i] == weight[j] ? 0.5 : 0.0;
      ++pairs;
    }
  }
  return wins / pairs;
}

// The seed prior as a weight: 1 on the shrunk box (the inner 6 × 6), 0 on the box's ring.
std::array<double, patch_count> seed_prior() {
  std::array<double, patch_count> q{};
  for (int i = 0; i < patch_count; ++i) {
    const int x = i % patches_per_side;
    const int y = i / patches_per_side;
    q[static_cast<std::size_t>(i)] =
        x > 0 && y > 0 && x < patches_per_side - 1 && y < patches_per_side - 1 ? 1.0 : 0.0;
  }
  return q;
}

PatchWeights learned_on(const LScene& s, const SgtParams& params = {}) {
  SgtTracker tracker(params);
  tracker.init(s.frames, s.box);
  return tracker.patch_weights();
}

// Over the four holes the learned weights rank object above background patches far better than
// the seed prior (AUC 0.5), and on each hole clearly better. The per-hole figure moves with the
// ISA's floating-point sums (hole 2: 0.90 on x86-64, 0.78 on aarch64), the mean much less.
TEST(SgtWeights, PatchWeightsTellTheObjectFromTheBackgroundInsideTheBox) {
  double mean = 0.0;
  for (int hole = 0; hole < 4; ++hole) {
    const LScene s = l_shaped(hole, 7 + static_cast<std::uint64_t>(hole));
    const std::array<double, patch_count> fraction = object_fraction(s.object, s.box);
    const double prior = auc(seed_prior(), fraction);
    const double learned = auc(learned_on(s), fraction);
    EXPECT_GT(learned, prior + 0.2) << "hole " << hole << ", seed prior " << prior;
    mean += learned / 4.0;
  }
  EXPECT_GT(mean, 0.85);
}

// The weights follow what is in the box: the quadrant showing background weighs less than the
// opposite one, wherever the hole is, and a seed-only model cannot say which quadrant it is.
TEST(SgtWeights, PatchWeightsMoveWithTheBackgroundInsideTheBox) {
  const auto quadrant_mean = [](const PatchWeights& w, int quadrant) {
    double sum = 0.0;
    for (int i = 0; i < patch_count; ++i) {
      const int x = i % patches_per_side;
      const int y = i / patches_per_side;
      if ((x >= patches_per_side / 2) == (quadrant % 2 == 1) &&
          (y >= patches_per_side / 2) == (quadrant / 2 == 1))
        sum += w[static_cast<std::size_t>(i)];
    }
    return sum / (patch_count / 4);
  };
  for (int hole = 0; hole < 4; ++hole) {
    const LScene s = l_shaped(hole, 7 + static_cast<std::uint64_t>(hole));
    const PatchWeights learned = learned_on(s);
    EXPECT_LT(quadrant_mean(learned, hole), quadrant_mean(learned, 3 - hole) - 0.2)
        << "hole " << hole;
  }
}

// The rendered striped target walking right over the checkerboard
// (tests/unit/tracker/rendered_scene.h).
Box walker_at(int k) { return {60.0 + 3.0 * k, 80.0 + 0.5 * k, 40.0, 60.0}; }

using Degrade = void (*)(FrameSet&, int k);

struct WeightTrace {
  std::vector<double> visible;   // r_V per frame
  std::vector<double> infrared;  // r_T per frame
  double overlap_after = 0.0;    // mean overlap from the fault on
};

// Tracks 40 frames of the walker, `degrade` applied from frame `from` on.
WeightTrace trace(Degrade degrade, int from) {
  SgtTracker tracker;
  tracker.init(test::render_scene(walker_at(0), 100, {width, height}), walker_at(0));
  WeightTrace t;
  int after = 0;
  for (int k = 1; k < 40; ++k) {
    FrameSet f =
        test::render_scene(walker_at(k), static_cast<std::uint64_t>(100 + k), {width, height});
    if (k >= from) degrade(f, k);
    const TrackResult r = tracker.update(f);
    // The weights Ψ gives the bands: r^m times the flat-image guard.
    t.visible.push_back(tracker.learned_weights()->modalities[0]);
    t.infrared.push_back(tracker.learned_weights()->modalities[1]);
    if (k >= from) {
      t.overlap_after += area_overlap(r.box, walker_at(k));
      ++after;
    }
  }
  t.overlap_after /= std::max(1, after);
  return t;
}

void thermal_noise(FrameSet& f, int k) {
  cv::RNG rng(static_cast<std::uint64_t>(k));
  rng.fill(f.infrared, cv::RNG::UNIFORM, 0, 256);
}
void thermal_blur(FrameSet& f, int) { cv::GaussianBlur(f.infrared, f.infrared, {0, 0}, 6.0); }
// A hot body in front of the target in the thermal band only (a heater, an engine).
void thermal_hot_occluder(FrameSet& f, int k) {
  const Box b = walker_at(k);
  cv::RNG rng(static_cast<std::uint64_t>(k));
  cv::Mat hot(static_cast<int>(b.h) + 20, static_cast<int>(b.w) + 20, CV_8UC1);
  rng.fill(hot, cv::RNG::UNIFORM, 225, 255);
  hot.copyTo(f.infrared(
      cv::Rect(static_cast<int>(b.x) - 11, static_cast<int>(b.y) - 11, hot.cols, hot.rows)));
}
void ccd_night(FrameSet& f, int k) {
  cv::Mat noise(f.visible.size(), CV_8UC3);
  cv::RNG(static_cast<std::uint64_t>(k)).fill(noise, cv::RNG::UNIFORM, 0, 24);
  f.visible.convertTo(f.visible, CV_8UC3, 0.08);
  f.visible += noise;
}
void ccd_glare(FrameSet& f, int) { f.visible.convertTo(f.visible, CV_8UC3, 3.0, 120.0); }

// Within three frames of the fault the faulty band weighs under half the other, and stays so;
// the track goes on in the other band.
void expect_band_falls(const WeightTrace& t, int faulty, const char* fault) {
  const std::vector<double>& bad = faulty == 0 ? t.visible : t.infrared;
  const std::vector<double>& good = faulty == 0 ? t.infrared : t.visible;
  for (std::size_t i = 10 + 3; i < bad.size(); ++i)
    EXPECT_LT(bad[i], 0.5 * good[i]) << fault << ", frame " << i + 1;
  for (std::size_t i = 0; i + 1 < 10; ++i) EXPECT_GT(bad[i], 0.3) << fault << ", frame " << i + 1;
  EXPECT_GT(t.overlap_after, 0.6) << fault;
}

TEST(SgtWeights, ACorruptedThermalBandLosesWeightAndTheTrackFollowsTheCcd) {
  expect_band_falls(trace(thermal_noise, 11), 1, "thermal noise");
  expect_band_falls(trace(thermal_blur, 11), 1, "thermal blur");
  expect_band_falls(trace(thermal_hot_occluder, 11), 1, "hot occluder");
}

TEST(SgtWeights, ADarkOrGlaringCcdLosesWeightAndTheTrackFollowsTheThermalBand) {
  expect_band_falls(trace(ccd_night, 11), 0, "night");
  expect_band_falls(trace(ccd_glare, 11), 0, "glare");
}

// Clean bands: neither weight collapses on any frame, and neither band is favoured over the run.
TEST(SgtWeights, CleanBandsKeepComparableWeights) {
  const WeightTrace t = trace([](FrameSet&, int) {}, 40);
  double log_ratio = 0.0;
  for (std::size_t i = 0; i < t.visible.size(); ++i) {
    EXPECT_GT(t.visible[i], 0.3) << "frame " << i + 1;
    EXPECT_GT(t.infrared[i], 0.3) << "frame " << i + 1;
    log_ratio += std::log(t.visible[i] / t.infrared[i]) / static_cast<double>(t.visible.size());
  }
  EXPECT_LT(std::abs(log_ratio), std::log(1.5));
}

// The walker passes behind a wall in both bands for six frames: no learning while it is hidden,
// and the track takes it up again when it comes out.
TEST(SgtWeights, AFullOcclusionClosesTheLearningGateAndTheTrackResumes) {
  SgtTracker tracker;
  tracker.init(test::render_scene(walker_at(0), 100, {width, height}), walker_at(0));
  double overlap_after = 0.0;
  for (int k = 1; k < 36; ++k) {
    FrameSet f =
        test::render_scene(walker_at(k), static_cast<std::uint64_t>(100 + k), {width, height});
    const bool hidden = k >= 14 && k < 20;
    if (hidden) {
      const Box b = walker_at(k);
      const cv::Rect wall(static_cast<int>(b.x) - 16, static_cast<int>(b.y) - 16,
                          static_cast<int>(b.w) + 32, static_cast<int>(b.h) + 32);
      f.visible(wall).setTo(cv::Scalar(150, 150, 150));
      f.infrared(wall).setTo(cv::Scalar(95));
    }
    const TrackResult r = tracker.update(f);
    // Trust comes back after `frames_to_trust` frames on the target again, one of which may be
    // spent searching a tile of the frame for it.
    const bool trusted_again = k >= 20 + SgtParams{}.state_rule.frames_to_trust;
    if (hidden || trusted_again) {
      EXPECT_EQ(tracker.learned_last_frame(), !hidden) << "frame " << k;
    }
    if (k >= 15 && k < 20) {
      EXPECT_NE(r.state, TrackState::tracking) << "frame " << k;
    }
    if (k >= 24) overlap_after += area_overlap(r.box, walker_at(k)) / 12.0;
  }
  EXPECT_GT(overlap_after, 0.6);
}

}  // namespace
}  // namespace rgbt::sgt
