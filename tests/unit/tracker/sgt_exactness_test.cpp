// SGT's fast paths against their plain forms, bit for bit: the simplex projection against a sort
// of every entry, the orientation bins and a row's gradients against turning each gradient round,
// the integral's 16-bit colour counts on a region of more than 2¹⁶ pixels, and the SVM's dot
// products four at a time against one at a time.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <opencv2/core.hpp>
#include <random>
#include <vector>

#include "tracker/sgt/graph_model.h"
#include "tracker/sgt/orientation_bins.h"
#include "tracker/sgt/region_features.h"
#include "tracker/sgt/structured_svm.h"

namespace rgbt::sgt {
namespace {

// The projection as it is usually stated: every entry sorted, taken largest first.
NodeArray project_by_full_sort(const NodeArray& v, int excluded) {
  std::vector<Real> sorted;
  for (int i = 0; i < node_count; ++i) {
    if (i != excluded) sorted.push_back(v(i));
  }
  std::sort(sorted.begin(), sorted.end(), std::greater<>());
  Real cumulative = 0;
  Real threshold = 0;
  for (std::size_t k = 0; k < sorted.size(); ++k) {
    const Real candidate = (cumulative + sorted[k] - 1) / static_cast<Real>(k + 1);
    if (sorted[k] - candidate <= 0) break;
    cumulative += sorted[k];
    threshold = candidate;
  }
  NodeArray a = (v - threshold).max(Real{0});
  a(excluded) = 0;
  return a;
}

TEST(SgtExactness, TheSimplexProjectionEqualsASortOfEveryEntry) {
  std::mt19937 random(1);
  std::uniform_real_distribution<float> wide(-40.0f, 0.0f);
  std::uniform_real_distribution<float> narrow(-1.5f, 0.0f);
  for (int t = 0; t < 20000; ++t) {
    NodeArray v;
    for (int i = 0; i < node_count; ++i) {
      const float x = t % 3 == 0 ? wide(random) : narrow(random);
      v(i) = t % 3 == 2 ? std::round(x * 4.0f) / 4.0f : x;  // quarters: many ties
    }
    const int excluded = t % node_count;
    ASSERT_TRUE((project_onto_simplex(v, excluded) == project_by_full_sort(v, excluded)).all())
        << "column " << t;
  }
}

// Entries so large that their sums round: the largest entry left out of the sort (at the top
// less 1) would stay too, and the projection must sort all of them. Found by a random search.
TEST(SgtExactness, TheSimplexProjectionSortsEveryEntryWhenRoundingKeepsOneBelowTheCut) {
  NodeArray v;
  const float top = 5738133.5f;
  for (int i = 0; i < node_count; ++i) v(i) = top - 10.0f * static_cast<float>(1 + i);
  v(0) = top;
  v(1) = 5738132.5f;
  v(2) = 5738133.0f;
  EXPECT_TRUE((project_onto_simplex(v, 99) == project_by_full_sort(v, 99)).all());
}

// The plain form: a gradient pointing down (or left) turned round, then the boundaries counted.
int orientation_bin_by_turning(float gx, float gy) {
  if (gy < 0.0f || (gy == 0.0f && gx < 0.0f)) {
    gx = -gx;
    gy = -gy;
  }
  int bin = 0;
  for (int k = 0; k < bins - 1; ++k)
    bin += gy * orientation_boundary.cosine[k] - gx * orientation_boundary.sine[k] >= 0.0f;
  return bin;
}

TEST(SgtExactness, OrientationBinsEqualTurningTheGradientRound) {
  // Signed zeros, the axes, and every boundary direction and its opposite, where a term is 0.
  std::vector<float> values = {0.0f, -0.0f, 1.0f, -1.0f, 255.0f, -255.0f, 1e-40f, -1e-40f};
  for (int k = 0; k < bins - 1; ++k) {
    for (const float scale : {1.0f, -1.0f, 37.0f}) {
      values.push_back(scale * orientation_boundary.cosine[static_cast<std::size_t>(k)]);
      values.push_back(scale * orientation_boundary.sine[static_cast<std::size_t>(k)]);
    }
  }
  for (const float gx : values) {
    for (const float gy : values) {
      EXPECT_EQ(orientation_bin(gx, gy), orientation_bin_by_turning(gx, gy))
          << "gx " << gx << ", gy " << gy;
    }
  }
  std::mt19937 random(2);
  std::uniform_real_distribution<float> gradient(-255.0f, 255.0f);
  for (int t = 0; t < 100000; ++t) {
    const float gx = gradient(random);
    const float gy = gradient(random);
    ASSERT_EQ(orientation_bin(gx, gy), orientation_bin_by_turning(gx, gy));
  }
}

TEST(SgtExactness, ARowsGradientsEqualCentralDifferencesOneSidedAtItsEnds) {
  std::mt19937 random(3);
  std::uniform_real_distribution<float> grey(0.0f, 255.0f);
  for (const int width : {2, 3, 4, 17, 64}) {
    std::vector<float> row(static_cast<std::size_t>(width));
    std::vector<float> up(row.size());
    std::vector<float> down(row.size());
    for (std::size_t u = 0; u < row.size(); ++u) {
      row[u] = grey(random);
      up[u] = grey(random);
      down[u] = grey(random);
    }
    std::vector<int> bin(row.size());
    std::vector<float> magnitude(row.size());
    row_gradients(row.data(), up.data(), down.data(), width, bin.data(), magnitude.data());
    for (int u = 0; u < width; ++u) {
      const auto at = [&](int x) { return row[static_cast<std::size_t>(x)]; };
      const float gx = at(std::min(u + 1, width - 1)) - at(std::max(u - 1, 0));
      const float gy = down[static_cast<std::size_t>(u)] - up[static_cast<std::size_t>(u)];
      EXPECT_EQ(bin[static_cast<std::size_t>(u)], orientation_bin_by_turning(gx, gy))
          << "width " << width << ", column " << u;
      EXPECT_EQ(magnitude[static_cast<std::size_t>(u)], std::sqrt(gx * gx + gy * gy));
    }
  }
}

// A region of 320 × 320 pixels of one colour: its integral's sums pass 2¹⁶ (102,400 at the last
// corner) and wrap, and every 40 × 40 patch still counts its 1,600 pixels in the colour's bin.
TEST(SgtExactness, PatchCountsAreExactWhereTheIntegralsSumsWrap) {
  RegionFeatures region(3, 320);
  const cv::Mat frame(320, 320, CV_8UC3, cv::Scalar(100, 150, 200));
  region.build(frame, {0.0, 0.0, 1.0, 320, 320}, 0.0, 0.0);
  std::vector<float> patches(static_cast<std::size_t>(region.descriptor_size()));
  region.describe({0.0, 0.0, 320.0, 320.0}, patches.data());
  const int per_patch = region.bins_per_patch();
  const std::array<int, 3> colour_bin = {100 * bins / 256, 150 * bins / 256, 200 * bins / 256};
  for (int p = 0; p < patch_count; ++p) {
    const float* patch = patches.data() + p * per_patch;
    for (int channel = 0; channel < 3; ++channel) {
      for (int b = 0; b < bins; ++b) {
        EXPECT_EQ(patch[channel * bins + b],
                  b == colour_bin[static_cast<std::size_t>(channel)] ? 1.0f : 0.0f)
            << "patch " << p << ", channel " << channel << ", bin " << b;
      }
    }
    for (int b = 0; b < bins; ++b) EXPECT_EQ(patch[3 * bins + b], 0.0f);  // a flat region
  }
}

// Entries from 1e-3 to 1e3 of both signs: each sum's rounding depends on the order of its
// additions, so one taken in any other order differs. Counts of 0 to 9 take the four-at-a-time
// groups and the remainder after them.
TEST(SgtExactness, DotProductsFourAtATimeEqualOneAtATime) {
  std::mt19937 random(3);
  std::uniform_real_distribution<float> exponent(-3.0f, 3.0f);
  std::bernoulli_distribution negative(0.5);
  const auto entry = [&] {
    return (negative(random) ? -1.0f : 1.0f) * std::pow(10.0f, exponent(random));
  };
  constexpr int dimensions = 301;
  for (int count = 0; count <= 9; ++count) {
    std::vector<float> a(dimensions);
    std::vector<float> b(static_cast<std::size_t>(count * dimensions));
    std::generate(a.begin(), a.end(), entry);
    std::generate(b.begin(), b.end(), entry);
    std::vector<float> out(static_cast<std::size_t>(count), -1.0f);
    dot_each(a.data(), b.data(), dimensions, count, out.data());
    for (int k = 0; k < count; ++k) {
      float plain = 0.0f;
      for (int d = 0; d < dimensions; ++d)
        plain += a[static_cast<std::size_t>(d)] * b[static_cast<std::size_t>(k * dimensions + d)];
      EXPECT_EQ(out[static_cast<std::size_t>(k)], plain) << "vector " << k << " of " << count;
    }
  }
}

}  // namespace
}  // namespace rgbt::sgt
