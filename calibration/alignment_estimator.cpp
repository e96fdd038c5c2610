// The drift estimator: edge-strength maps of both bands, an exhaustive correlation search on a
// coarse pyramid level, then a coarse-to-fine correlation-maximising refinement to sub-pixel.
#include "calibration/alignment_estimator.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace rgbt::calibration {
namespace {

// The exhaustive search runs on the first level where the search range has shrunk to this.
constexpr int coarse_radius_limit = 3;
// Levels are not made smaller than this: below it there are too few edges to correlate.
constexpr int smallest_level_side = 24;
constexpr int smallest_region_side = 8;
constexpr std::size_t coarse_candidates = 3;
constexpr int refinement_steps = 12;
constexpr double converged_step = 0.005;  // level pixels
// A stage of the refinement runs the correlation steps that visit this many times the finest
// level's pixels: at 640x480 about as long as the other stages (docs/calibration.md).
constexpr std::size_t refinement_frames_per_stage = 1;
// A stage making a grey image reads at most this much of the frame: a 640x480 BGR frame takes
// three, a Y16 one two.
constexpr std::size_t grey_bytes_per_stage = 320 * 1024;
// Edge strength is divided by its local mean over this box (working pixels) plus this share of
// the frame's mean: the bands' contrasts differ region by region, and a few strong edges in one
// band must not outweigh everything else.
constexpr int contrast_radius = 8;
constexpr float contrast_floor = 0.5f;
constexpr int feature_smoothing_passes = 2;
// Mean gradient below this (grey levels per pixel) is a frame with nothing to align on.
constexpr double flat_gradient = 1e-3;

[[noreturn]] void reject(const std::string& what) {
  throw std::invalid_argument("alignment estimator: " + what);
}

void require(bool ok, const std::string& what) {
  if (!ok) reject(what);
}

void validate(const AlignmentEstimatorConfig& c) {
  require(c.width > 0, "width must be positive, got " + std::to_string(c.width));
  require(c.height > 0, "height must be positive, got " + std::to_string(c.height));
  require(c.search_px > 0, "search_px must be positive, got " + std::to_string(c.search_px));
  require(c.decimation >= 1, "decimation must be at least 1, got " + std::to_string(c.decimation));
  require(c.min_confidence >= 0.0 && c.min_confidence <= 1.0,
          "min_confidence must be in [0, 1], got " + std::to_string(c.min_confidence));
}

std::size_t at(int x, int y, int width) {
  return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
         static_cast<std::size_t>(x);
}

// Runs f(x) over [begin, end) in blocks of eight and then one by one: a loop of known length
// the compiler turns into vector code at -O2 too. No f writes where another x reads, so the
// compiler is told not to check for that at run time.
constexpr int block = 8;

template <typename F>
void each(int begin, int end, F f) {
  int x = begin;
  for (; x + block <= end; x += block)
#pragma GCC ivdep
    for (int k = 0; k < block; ++k) f(x + k);
  for (; x < end; ++x) f(x);
}

// Sums over [begin, end) added into `total`; terms(x, k, sums) adds pixel x's terms into lane
// k of each sum. Independent lanes let the compiler use vector registers without reordering a
// float sum, and a row's partial sums stay short enough for float.
constexpr int lanes = 4;

template <int n, typename Terms>
void lane_sums(int begin, int end, Terms terms, double (&total)[n]) {
  float sums[n][lanes] = {};
  int x = begin;
  for (; x + lanes <= end; x += lanes)
#pragma GCC ivdep
    for (int k = 0; k < lanes; ++k) terms(x + k, k, sums);
  for (; x < end; ++x) terms(x, 0, sums);
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < lanes; ++k) total[j] += sums[j][k];
}

// Block average of `d`×`d` pixels, luminance for BGR: the working-size grey image. `row` holds
// one input row's grey levels. Rows [from, to) of the grey image.
template <typename Pixel, int channels>
void decimate(const cv::Mat& frame, int d, int width, int from, int to, float* row, float* out) {
  const int used = width * d;
  const float norm = 1.0f / static_cast<float>(d * d);
  for (int y = from; y < to; ++y) {
    float* r = row;
    for (int k = 0; k < d; ++k) {
      const Pixel* in = frame.ptr<Pixel>(y * d + k);
      const float keep = k == 0 ? 0.0f : 1.0f;
      each(0, used, [=](int x) {
        if constexpr (channels == 3)
          r[x] = keep * r[x] + 0.114f * in[3 * x] + 0.587f * in[3 * x + 1] + 0.299f * in[3 * x + 2];
        else
          r[x] = keep * r[x] + static_cast<float>(in[x]);
      });
    }
    float* o = out + at(0, y, width);
    each(0, width, [=](int x) {
      float sum = 0.0f;
      for (int j = 0; j < d; ++j) sum += r[x * d + j];
      o[x] = norm * sum;
    });
  }
}

// [1 2 1]/4 in each direction, the edge pixel repeated; `in` and `out` may be the same buffer.
void binomial(const float* in, float* tmp, float* out, int width, int height) {
  for (int y = 0; y < height; ++y) {
    const float* r = in + at(0, y, width);
    float* t = tmp + at(0, y, width);
    t[0] = 0.75f * r[0] + 0.25f * r[1];
    each(1, width - 1, [=](int x) { t[x] = 0.25f * (r[x - 1] + r[x + 1]) + 0.5f * r[x]; });
    t[width - 1] = 0.75f * r[width - 1] + 0.25f * r[width - 2];
  }
  for (int y = 0; y < height; ++y) {
    const float* up = tmp + at(0, std::max(y - 1, 0), width);
    const float* mid = tmp + at(0, y, width);
    const float* down = tmp + at(0, std::min(y + 1, height - 1), width);
    float* o = out + at(0, y, width);
    each(0, width, [=](int x) { o[x] = 0.25f * (up[x] + down[x]) + 0.5f * mid[x]; });
  }
}

// |g| to within 4 % as max + 0.4 min of |gx|, |gy| (no square root, so it vectorises); the
// error depends only on the edge's direction, which both bands share.
float magnitude(float gx, float gy) {
  const float ax = std::abs(gx), ay = std::abs(gy);
  return 0.96f * std::max(ax, ay) + 0.4f * std::min(ax, ay);
}

// Gradient magnitude by central differences, the edge pixel repeated; returns its mean.
double gradient_magnitude(const float* in, float* out, int width, int height) {
  double total = 0.0;
  for (int y = 0; y < height; ++y) {
    const float* up = in + at(0, std::max(y - 1, 0), width);
    const float* mid = in + at(0, y, width);
    const float* down = in + at(0, std::min(y + 1, height - 1), width);
    float* o = out + at(0, y, width);
    const auto half = [=](float a, float b) { return 0.5f * (a - b); };
    o[0] = magnitude(half(mid[1], mid[0]), half(down[0], up[0]));
    each(1, width - 1,
         [=](int x) { o[x] = magnitude(half(mid[x + 1], mid[x - 1]), half(down[x], up[x])); });
    const int e = width - 1;
    o[e] = magnitude(half(mid[e], mid[e - 1]), half(down[e], up[e]));
    double sum[1] = {};
    lane_sums<1>(
        0, width, [=](int x, int k, float(&s)[1][lanes]) { s[0][k] += o[x]; }, sum);
    total += sum[0];
  }
  return total / static_cast<double>(at(0, height, width));
}

// Mean over a (2r+1)² box, the edge pixel repeated, by running sums in two passes: along each
// row into `tmp`, then down the columns of `tmp` with one running sum per column kept in
// `columns`.
void box_rows(const float* in, float* tmp, int width, int height, int r) {
  for (int y = 0; y < height; ++y) {
    const float* row = in + at(0, y, width);
    float* t = tmp + at(0, y, width);
    float sum = 0.0f;
    for (int k = -r; k <= r; ++k) sum += row[std::clamp(k, 0, width - 1)];
    for (int x = 0; x < width; ++x) {
      t[x] = sum;
      sum += row[std::min(x + r + 1, width - 1)] - row[std::max(x - r, 0)];
    }
  }
}

void box_columns(const float* tmp, float* columns, float* out, int width, int height, int r) {
  const float norm = 1.0f / static_cast<float>((2 * r + 1) * (2 * r + 1));
  float* c = columns;
  std::fill(c, c + width, 0.0f);
  for (int k = -r; k <= r; ++k) {
    const float* row = tmp + at(0, std::clamp(k, 0, height - 1), width);
    each(0, width, [=](int x) { c[x] += row[x]; });
  }
  for (int y = 0; y < height; ++y) {
    const float* enter = tmp + at(0, std::min(y + r + 1, height - 1), width);
    const float* leave = tmp + at(0, std::max(y - r, 0), width);
    float* o = out + at(0, y, width);
    each(0, width, [=](int x) {
      o[x] = c[x] * norm;
      c[x] += enter[x] - leave[x];
    });
  }
}

void halve(const std::vector<float>& in, int in_width, std::vector<float>& out, int width,
           int height) {
  for (int y = 0; y < height; ++y) {
    const float* a = in.data() + at(0, 2 * y, in_width);
    const float* b = a + in_width;
    float* o = out.data() + at(0, y, width);
    each(0, width,
         [=](int x) { o[x] = 0.25f * (a[2 * x] + a[2 * x + 1] + b[2 * x] + b[2 * x + 1]); });
  }
}

// The margin that keeps every shift within `reach` level pixels, and the gradient of the
// sampled map, on the map.
int margin_for(double reach) { return static_cast<int>(std::ceil(reach)) + 2; }

}  // namespace

// The CCD map's moments over the compared region: they do not change while the shift is
// refined.
void AlignmentEstimator::Level::measure_visible() {
  double s[2] = {};
  for (int y = margin; y < height - margin; ++y) {
    const float* r = visible.data() + at(0, y, width);
    lane_sums<2>(
        margin, width - margin,
        [=](int x, int k, float(&t)[2][lanes]) {
          t[0][k] += r[x];
          t[1][k] += r[x] * r[x];
        },
        s);
  }
  n = static_cast<double>(width - 2 * margin) * (height - 2 * margin);
  mean_r = s[0] / n;
  rr = s[1] - s[0] * mean_r;
}

// The thermal map sampled at p − shift over the compared region and one pixel around it, for
// its gradient. Bilinear, so one set of weights serves the whole region.
void AlignmentEstimator::Level::warp_infrared(double sx, double sy) {
  const int ox = static_cast<int>(std::floor(-sx));
  const int oy = static_cast<int>(std::floor(-sy));
  const auto fx = static_cast<float>(-sx - ox);
  const auto fy = static_cast<float>(-sy - oy);
  const float w00 = (1 - fx) * (1 - fy), w01 = fx * (1 - fy), w10 = (1 - fx) * fy, w11 = fx * fy;
  for (int y = margin - 1; y < height - margin + 1; ++y) {
    const float* p = infrared.data() + at(0, y + oy, width) + ox;
    const float* q = p + width;
    float* out = warped.data() + at(0, y, width);
    each(margin - 1, width - margin + 1,
         [=](int x) { out[x] = w00 * p[x] + w01 * p[x + 1] + w10 * q[x] + w11 * q[x + 1]; });
  }
}

// One step of the enhanced-correlation iteration (Evangelidis & Psarakis, 2008) for a pure
// translation: the sampled thermal map, linearised in the shift, is correlated with the CCD map
// and the correlation coefficient maximised in closed form. Gain and offset between the maps
// drop out.
AlignmentEstimator::Step AlignmentEstimator::Level::step(double sx, double sy) {
  Step out;
  if (std::abs(sx) > reach || std::abs(sy) > reach) return out;
  warp_infrared(sx, sy);
  double s[12] = {};
  for (int y = margin; y < height - margin; ++y) {
    const float* r = visible.data() + at(0, y, width);
    const float* w = warped.data() + at(0, y, width);
    const float* up = w - width;
    const float* down = w + width;
    lane_sums<12>(
        margin, width - margin,
        [=](int x, int k, float(&t)[12][lanes]) {
          const float gx = 0.5f * (w[x + 1] - w[x - 1]);
          const float gy = 0.5f * (down[x] - up[x]);
          t[0][k] += w[x], t[1][k] += w[x] * w[x], t[2][k] += r[x] * w[x];
          t[3][k] += gx, t[4][k] += gy;
          t[5][k] += gx * gx, t[6][k] += gy * gy, t[7][k] += gx * gy;
          t[8][k] += gx * r[x], t[9][k] += gy * r[x];
          t[10][k] += gx * w[x], t[11][k] += gy * w[x];
        },
        s);
  }
  const double mean_w = s[0] / n, mean_gx = s[3] / n, mean_gy = s[4] / n;
  const double ww = s[1] - s[0] * mean_w, rw = s[2] - s[0] * mean_r;
  const double xx = s[5] - s[3] * mean_gx, yy = s[6] - s[4] * mean_gy, xy = s[7] - s[3] * mean_gy;
  // The sampled map's derivative in the shift is minus its gradient.
  const double jr_x = -(s[8] - s[3] * mean_r), jr_y = -(s[9] - s[4] * mean_r);
  const double jw_x = -(s[10] - s[3] * mean_w), jw_y = -(s[11] - s[4] * mean_w);
  const double det = xx * yy - xy * xy;
  if (rr <= 0.0 || ww <= 0.0 || det <= 1e-12 * (xx + yy) * (xx + yy)) return out;
  out.correlation = rw / std::sqrt(rr * ww);
  const auto solve = [&](double bx, double by, double& ux, double& uy) {
    ux = (yy * bx - xy * by) / det;
    uy = (xx * by - xy * bx) / det;
  };
  double hx = 0.0, hy = 0.0;
  solve(jw_x, jw_y, hx, hy);
  const double numerator = ww - (jw_x * hx + jw_y * hy);
  const double denominator = rw - (jr_x * hx + jr_y * hy);
  // Where the linearised correlation has no maximum, a Gauss-Newton step on the maps scaled to
  // the same energy still heads uphill.
  const double lambda = denominator > 0.0 ? numerator / denominator : std::sqrt(ww / rr);
  solve(lambda * jr_x - jw_x, lambda * jr_y - jw_y, out.dx, out.dy);
  out.ok = true;
  return out;
}

AlignmentEstimator::AlignmentEstimator(const AlignmentEstimatorConfig& config) : c_(config) {
  validate(c_);
  const auto level_at = [&](int width, int height, double scale) {
    Level level;
    level.width = width;
    level.height = height;
    level.scale = scale;
    level.reach = c_.search_px / scale + 1.0;
    level.margin = margin_for(level.reach);
    return level;
  };
  const auto fits = [](const Level& level) {
    return std::min(level.width, level.height) - 2 * level.margin >= smallest_region_side;
  };
  levels_.push_back(level_at(c_.width / c_.decimation, c_.height / c_.decimation, c_.decimation));
  require(fits(levels_.back()),
          "width and height (" + std::to_string(c_.width) + "x" + std::to_string(c_.height) +
              ") leave nothing to compare at search_px " + std::to_string(c_.search_px) +
              " and decimation " + std::to_string(c_.decimation));
  while (c_.search_px / levels_.back().scale > coarse_radius_limit) {
    const Level& finer = levels_.back();
    Level next = level_at(finer.width / 2, finer.height / 2, finer.scale * 2.0);
    if (std::min(next.width, next.height) < smallest_level_side || !fits(next)) break;
    levels_.push_back(std::move(next));
  }
  for (Level& level : levels_) {
    const std::size_t size = at(0, level.height, level.width);
    for (auto* map : {&level.visible, &level.infrared, &level.warped}) map->assign(size, 0.0f);
  }
  coarse_ = static_cast<int>(levels_.size()) - 1;
  coarse_radius_ = static_cast<int>(std::ceil(c_.search_px / levels_.back().scale));
  const std::size_t size = levels_.front().visible.size();
  const auto pixels = static_cast<std::size_t>(c_.width) * static_cast<std::size_t>(c_.height);
  bands_[0].bytes.assign(3 * pixels, 0);  // BGR
  bands_[1].bytes.assign(2 * pixels, 0);  // Y16
  bands_[0].flat = "no structure in the visible frame";
  bands_[1].flat = "no structure in the infrared frame";
  for (Band& band : bands_) band.grey.assign(size, 0.0f);
  scratch_.assign(size, 0.0f);
  row_.assign(static_cast<std::size_t>(c_.width), 0.0f);
  columns_.assign(static_cast<std::size_t>(levels_.front().width), 0.0f);
  const int side = 2 * coarse_radius_ + 1;
  scores_.assign(static_cast<std::size_t>(side * side), 0.0f);
  candidates_.reserve(coarse_candidates + 1);
}

// The messages are built only when a check fails: estimate() allocates nothing otherwise.
void AlignmentEstimator::check_frames(const cv::Mat& visible, const cv::Mat& infrared) const {
  const auto check_size = [this](const cv::Mat& frame, const char* band) {
    if (frame.cols == c_.width && frame.rows == c_.height) return;
    reject(std::string(band) + " frame is " + std::to_string(frame.cols) + "x" +
           std::to_string(frame.rows) + ", configured for " + std::to_string(c_.width) + "x" +
           std::to_string(c_.height));
  };
  check_size(visible, "visible");
  check_size(infrared, "infrared");
  if (visible.type() != CV_8UC3 && visible.type() != CV_8UC1)
    reject("visible frame must be CV_8UC3 or CV_8UC1");
  if (infrared.type() != CV_8UC1 && infrared.type() != CV_16UC1)
    reject("infrared frame must be CV_8UC1 or CV_16UC1");
}

std::vector<float>& AlignmentEstimator::edges_of(std::size_t band) {
  return band == 0 ? levels_.front().visible : levels_.front().infrared;
}

// The number of row bands the band's grey image is made in, a stage each: each reads at most
// `grey_bytes_per_stage` of the frame.
int AlignmentEstimator::grey_parts(const Band& band) const {
  const std::size_t bytes = band.frame.total() * band.frame.elemSize();
  const auto parts = static_cast<int>((bytes + grey_bytes_per_stage - 1) / grey_bytes_per_stage);
  return std::clamp(parts, 1, levels_.front().height);
}

void AlignmentEstimator::load_grey(Band& band, int part) {
  const int d = c_.decimation;
  const int width = levels_.front().width;
  const int height = levels_.front().height;
  const int from = height * part / grey_parts(band);
  const int to = height * (part + 1) / grey_parts(band);
  float* out = band.grey.data();
  switch (band.frame.type()) {
    case CV_8UC3:
      return decimate<std::uint8_t, 3>(band.frame, d, width, from, to, row_.data(), out);
    case CV_16UC1:
      return decimate<std::uint16_t, 1>(band.frame, d, width, from, to, row_.data(), out);
    default:
      return decimate<std::uint8_t, 1>(band.frame, d, width, from, to, row_.data(), out);
  }
}

// The edge map is the gradient magnitude of the grey image, smoothed first, divided by its local
// mean, then smoothed: what both bands share is where edges are, not their sign or contrast.
// Each step is a stage; they use up `band.grey`.
void AlignmentEstimator::smooth_grey(Band& band) {
  binomial(band.grey.data(), scratch_.data(), band.grey.data(), levels_.front().width,
           levels_.front().height);
}

void AlignmentEstimator::take_gradient(Band& band, std::vector<float>& edges) {
  band.mean_gradient = gradient_magnitude(band.grey.data(), edges.data(), levels_.front().width,
                                          levels_.front().height);
}

void AlignmentEstimator::sum_local_rows(std::vector<float>& edges) {
  box_rows(edges.data(), scratch_.data(), levels_.front().width, levels_.front().height,
           contrast_radius);
}

void AlignmentEstimator::divide_by_local_contrast(Band& band, std::vector<float>& edges) {
  box_columns(scratch_.data(), columns_.data(), band.grey.data(), levels_.front().width,
              levels_.front().height, contrast_radius);
  const auto floor = static_cast<float>(contrast_floor * band.mean_gradient);
  float* o = edges.data();
  const float* local = band.grey.data();
  each(0, static_cast<int>(edges.size()), [=](int i) { o[i] /= local[i] + floor; });
}

void AlignmentEstimator::smooth_features(std::vector<float>& edges) {
  for (int pass = 0; pass < feature_smoothing_passes; ++pass)
    binomial(edges.data(), scratch_.data(), edges.data(), levels_.front().width,
             levels_.front().height);
}

void AlignmentEstimator::build_pyramids() {
  for (std::size_t l = 1; l < levels_.size(); ++l) {
    const Level& finer = levels_[l - 1];
    Level& level = levels_[l];
    halve(finer.visible, finer.width, level.visible, level.width, level.height);
    halve(finer.infrared, finer.width, level.infrared, level.width, level.height);
  }
  for (Level& level : levels_) level.measure_visible();
}

// Correlation coefficient at every integer shift of the coarse level; its few best local
// maxima become candidates, so a repeated structure cannot trap the refinement.
void AlignmentEstimator::coarse_search() {
  const Level& level = levels_[static_cast<std::size_t>(coarse_)];
  const int w = level.width;
  const int m = level.margin;
  const int r = coarse_radius_;
  const int side = 2 * r + 1;
  const auto score_at = [&](int sx, int sy) -> float& {
    return scores_[static_cast<std::size_t>((sy + r) * side + sx + r)];
  };
  for (int sy = -r; sy <= r; ++sy)
    for (int sx = -r; sx <= r; ++sx) {
      double s[3] = {};
      for (int y = m; y < level.height - m; ++y) {
        const float* v = level.visible.data() + at(0, y, w);
        const float* t = level.infrared.data() + at(0, y - sy, w) - sx;
        lane_sums<3>(
            m, w - m,
            [=](int x, int k, float(&u)[3][lanes]) {
              u[0][k] += t[x];
              u[1][k] += t[x] * t[x];
              u[2][k] += v[x] * t[x];
            },
            s);
      }
      const double ii = s[1] - s[0] * s[0] / level.n;
      const double vi = s[2] - s[0] * level.mean_r;
      score_at(sx, sy) =
          level.rr > 0.0 && ii > 0.0 ? static_cast<float>(vi / std::sqrt(level.rr * ii)) : -1.0f;
    }
  candidates_.clear();
  for (int sy = -r; sy <= r; ++sy)
    for (int sx = -r; sx <= r; ++sx) {
      const float score = score_at(sx, sy);
      bool peak = true;
      for (int ny = std::max(sy - 1, -r); ny <= std::min(sy + 1, r); ++ny)
        for (int nx = std::max(sx - 1, -r); nx <= std::min(sx + 1, r); ++nx)
          peak = peak && score_at(nx, ny) <= score;
      if (!peak) continue;
      candidates_.push_back({static_cast<double>(sx), static_cast<double>(sy), score});
      std::sort(candidates_.begin(), candidates_.end(), [](const Candidate& a, const Candidate& b) {
        return a.correlation > b.correlation;
      });
      if (candidates_.size() > coarse_candidates) candidates_.pop_back();
    }
}

// One correlation step from the candidate's shift, the `steps_taken`+1st at this level: lost when
// it starts outside the search range or the maps give no step there, or when it ends outside the
// range; settled once it converges or has taken all its steps within range.
AlignmentEstimator::Refined AlignmentEstimator::refine_step(Level& level, Candidate& candidate,
                                                            int steps_taken) {
  const Step step = level.step(candidate.x, candidate.y);
  if (!step.ok) return Refined::lost;
  candidate.correlation = step.correlation;
  candidate.x += step.dx;
  candidate.y += step.dy;
  if (!(std::hypot(step.dx, step.dy) < converged_step) && steps_taken + 1 < refinement_steps)
    return Refined::going;
  const bool within = std::abs(candidate.x) <= level.reach && std::abs(candidate.y) <= level.reach;
  return within ? Refined::settled : Refined::lost;
}

AlignmentShift AlignmentEstimator::estimate(const cv::Mat& visible, const cv::Mat& infrared) {
  start(visible, infrared);
  bool finished = false;
  while (!finished) finished = advance();
  return result_;
}

void AlignmentEstimator::start(const cv::Mat& visible, const cv::Mat& infrared) {
  check_frames(visible, infrared);
  for (std::size_t b = 0; b < bands_.size(); ++b) {
    const cv::Mat& frame = b == 0 ? visible : infrared;
    Band& band = bands_[b];
    band.frame = cv::Mat(frame.rows, frame.cols, frame.type(), band.bytes.data());
    frame.copyTo(band.frame);
  }
  result_ = AlignmentShift{};
  band_ = 0;
  part_ = 0;
  stage_ = Stage::grey;
}

// A band's next step; a flat band ends the estimate with its reason.
void AlignmentEstimator::run_band_stage() {
  Band& band = bands_[band_];
  std::vector<float>& edges = edges_of(band_);
  switch (stage_) {
    case Stage::grey:
      load_grey(band, part_);
      if (++part_ == grey_parts(band)) stage_ = Stage::smoothed_grey;
      return;
    case Stage::smoothed_grey:
      smooth_grey(band);
      stage_ = Stage::gradient;
      return;
    case Stage::gradient:
      take_gradient(band, edges);
      stage_ = Stage::local_rows;
      if (band.mean_gradient >= flat_gradient) return;
      finish(band.flat);
      return;
    case Stage::local_rows:
      sum_local_rows(edges);
      stage_ = Stage::contrast;
      return;
    case Stage::contrast:
      divide_by_local_contrast(band, edges);
      stage_ = Stage::features;
      return;
    case Stage::features:
      smooth_features(edges);
      ++band_;
      part_ = 0;
      stage_ = band_ < bands_.size() ? Stage::grey : Stage::coarse_search;
      return;
    case Stage::coarse_search:
    case Stage::refinement:
    case Stage::done:
      return;  // not a band's
  }
}

bool AlignmentEstimator::advance() {
  switch (stage_) {
    case Stage::coarse_search:
      build_pyramids();
      coarse_search();
      start_refinement();
      break;
    case Stage::refinement:
      refine_some();
      break;
    case Stage::done:
      break;
    case Stage::grey:
    case Stage::smoothed_grey:
    case Stage::gradient:
    case Stage::local_rows:
    case Stage::contrast:
    case Stage::features:
      run_band_stage();
      break;
  }
  return stage_ == Stage::done;
}

// The coarse search's candidates are refined on its level first, one after the other; the best
// of them goes on to the finer levels.
void AlignmentEstimator::start_refinement() {
  best_ = Candidate{};
  candidate_ = 0;
  level_ = static_cast<std::size_t>(coarse_);
  steps_ = 0;
  stage_ = Stage::refinement;
  if (candidates_.empty()) end_candidates();
}

// As many correlation steps as visit at most `refinement_frames_per_stage` times the finest
// level's pixels, and at least one: a step costs what four a level coarser do.
void AlignmentEstimator::refine_some() {
  const auto pixels = [](const Level& level) { return at(0, level.height, level.width); };
  const std::size_t budget = refinement_frames_per_stage * pixels(levels_.front());
  for (std::size_t spent = 0; stage_ == Stage::refinement;) {
    const bool on_candidates = candidate_ < candidates_.size();
    Level& level = levels_[level_];
    if (spent > 0 && spent + pixels(level) > budget) return;  // the next stage's step
    Candidate& candidate = on_candidates ? candidates_[candidate_] : best_;
    const Refined refined = refine_step(level, candidate, steps_++);
    spent += pixels(level);
    if (refined == Refined::going) continue;
    steps_ = 0;
    if (on_candidates) {
      if (refined == Refined::settled && candidate.correlation > best_.correlation)
        best_ = candidate;
      if (++candidate_ == candidates_.size()) end_candidates();
    } else if (refined == Refined::lost) {
      finish("the refinement left the search range");
    } else {
      descend();
    }
  }
}

void AlignmentEstimator::end_candidates() {
  if (best_.correlation <= 0.0)
    return finish("the bands do not correlate at any shift in the search range");
  descend();
}

// From a level the best shift settled on to the next finer one, or to the result.
void AlignmentEstimator::descend() {
  if (level_ == 0) {
    result_ = judge(best_);
    stage_ = Stage::done;
    return;
  }
  --level_;
  best_.x *= 2.0;
  best_.y *= 2.0;
}

void AlignmentEstimator::finish(const char* reason) {
  result_.reason = reason;
  stage_ = Stage::done;
}

// Confidence: the correlation coefficient of the edge maps at the shift found, from what
// unrelated scenes reach (roadscene frames paired with the wrong thermal frame: at most 0.14)
// to what well-registered, edge-rich scenes reach (0.5; real pairs there: 0.2 to 0.7).
AlignmentShift AlignmentEstimator::judge(const Candidate& best) const {
  constexpr double chance_correlation = 0.1;
  constexpr double full_correlation = 0.5;
  AlignmentShift shift;
  shift.dx = best.x * levels_.front().scale;
  shift.dy = best.y * levels_.front().scale;
  shift.confidence = std::clamp(
      (best.correlation - chance_correlation) / (full_correlation - chance_correlation), 0.0, 1.0);
  shift.valid = shift.confidence >= c_.min_confidence;
  if (!shift.valid) shift.reason = "the bands correlate too weakly";
  return shift;
}

}  // namespace rgbt::calibration
