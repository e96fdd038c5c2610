// Collimator target detection: threshold a smoothed copy against the noise to find exactly one
// target, then a Gaussian-weighted centroid on the background-subtracted frame for its centre.
#include "calibration/collimator_target.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace rgbt::calibration {
namespace {

constexpr double gaussian_sigma_per_mad = 1.4826;

double median_of(std::vector<float> values) {
  if (values.empty()) return 0.0;
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

std::vector<float> pixels_of(const cv::Mat& image) {
  std::vector<float> values;
  values.reserve(image.total());
  for (int y = 0; y < image.rows; ++y) {
    const float* row = image.ptr<float>(y);
    values.insert(values.end(), row, row + image.cols);
  }
  return values;
}

// The target's signal: positive on the target whatever its polarity, in the sensor's units.
cv::Mat signal_of(const cv::Mat& image, TargetPolarity polarity) {
  cv::Mat grey = image;
  if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  cv::Mat signal;
  grey.convertTo(signal, CV_32F, polarity == TargetPolarity::dark ? -1.0 : 1.0);
  return signal;
}

double full_scale_of(const cv::Mat& image, const TargetSpec& spec) {
  if (spec.full_scale > 0.0) return spec.full_scale;
  return image.depth() == CV_16U ? 65535.0 : 255.0;
}

struct Candidate {
  cv::Rect bounds;
  int label = 0;
  int area = 0;
  double peak = 0.0;
  cv::Point peak_at;
};

// The blobs of the smoothed signal that stand `spec.min_contrast_sigma` above the background.
std::vector<Candidate> candidates(const cv::Mat& smoothed, double threshold, const TargetSpec& spec,
                                  cv::Mat& labels) {
  cv::Mat mask = smoothed > threshold;
  cv::Mat stats;
  cv::Mat centroids;
  const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
  std::vector<Candidate> found;
  for (int label = 1; label < n; ++label) {
    Candidate c;
    c.label = label;
    c.area = stats.at<int>(label, cv::CC_STAT_AREA);
    if (c.area < spec.min_area_px) continue;
    c.bounds = {stats.at<int>(label, cv::CC_STAT_LEFT), stats.at<int>(label, cv::CC_STAT_TOP),
                stats.at<int>(label, cv::CC_STAT_WIDTH), stats.at<int>(label, cv::CC_STAT_HEIGHT)};
    double peak = 0.0;
    cv::minMaxLoc(smoothed(c.bounds), nullptr, &peak, nullptr, &c.peak_at,
                  labels(c.bounds) == label);
    c.peak = peak;
    c.peak_at += c.bounds.tl();
    found.push_back(c);
  }
  return found;
}

// Weights fall off as a Gaussian of `across` sigma in the coordinate being found and `along` in
// the other: for a cross, the bar that runs along that coordinate then counts over its length.
struct CentroidWindow {
  double across = 1.0;
  double along = 1.0;
};

// One coordinate's update: the weighted mean of the signal's offsets from the current centre.
// Symmetric weights about the centre leave a point-symmetric target's centre as the fixed point.
cv::Point2d centroid_step(const cv::Mat& signal, cv::Point2d centre, CentroidWindow w,
                          const cv::Rect& window) {
  double sum_x = 0.0;
  double sum_wx = 0.0;
  double sum_y = 0.0;
  double sum_wy = 0.0;
  for (int y = window.y; y < window.y + window.height; ++y) {
    const float* row = signal.ptr<float>(y);
    const double oy = y - centre.y;
    const double gy_across = std::exp(-0.5 * oy * oy / (w.across * w.across));
    const double gy_along = std::exp(-0.5 * oy * oy / (w.along * w.along));
    for (int x = window.x; x < window.x + window.width; ++x) {
      const double ox = x - centre.x;
      const double gx_across = std::exp(-0.5 * ox * ox / (w.across * w.across));
      const double gx_along = std::exp(-0.5 * ox * ox / (w.along * w.along));
      const double s = row[x];
      sum_x += s * gx_across * gy_along;
      sum_wx += s * gx_across * gy_along * ox;
      sum_y += s * gy_across * gx_along;
      sum_wy += s * gy_across * gx_along * oy;
    }
  }
  if (sum_x <= 0.0 || sum_y <= 0.0) return centre;
  return {centre.x + sum_wx / sum_x, centre.y + sum_wy / sum_y};
}

std::string at(cv::Point2d p) {
  char text[48];
  std::snprintf(text, sizeof text, "(%.1f, %.1f)", p.x, p.y);
  return text;
}

// The background next to the target: the median of a ring just outside its window.
double local_background(const cv::Mat& signal, const cv::Rect& inner) {
  const cv::Rect image(0, 0, signal.cols, signal.rows);
  const cv::Rect outer = (inner + cv::Size(4, 4) - cv::Point(2, 2)) & image;
  std::vector<float> ring;
  for (int y = outer.y; y < outer.y + outer.height; ++y)
    for (int x = outer.x; x < outer.x + outer.width; ++x)
      if (!inner.contains({x, y})) ring.push_back(signal.at<float>(y, x));
  return median_of(ring);
}

// The share of the target's core (above half its peak) that the sensor clipped: a whole core
// clipped is a plateau, whose centre rests on a few edge pixels and on blooming.
double saturated_fraction(const cv::Mat& image, const cv::Mat& signal, const Candidate& c,
                          const TargetSpec& spec) {
  cv::Mat grey = image;
  if (image.channels() == 3) cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
  cv::Mat values;
  grey(c.bounds).convertTo(values, CV_32F);
  const cv::Mat clipped = spec.polarity == TargetPolarity::bright
                              ? values >= full_scale_of(image, spec)
                              : values <= 0.0;
  const cv::Mat local = signal(c.bounds) - local_background(signal, c.bounds);
  double peak = 0.0;
  cv::minMaxLoc(local, nullptr, &peak);
  const cv::Mat core = local > 0.5 * peak;
  const int core_area = cv::countNonZero(core);
  return core_area == 0 ? 0.0 : static_cast<double>(cv::countNonZero(clipped & core)) / core_area;
}

DetectionResult refused(std::string reason) { return {false, {}, std::move(reason)}; }

}  // namespace

DetectionResult detect_target(const cv::Mat& image, const TargetSpec& spec) {
  if (image.empty()) return refused("empty image");
  if (image.depth() != CV_8U && image.depth() != CV_16U)
    return refused("unsupported pixel type: expected 8-bit grey or BGR, or 16-bit grey");
  cv::Mat signal = signal_of(image, spec.polarity);
  cv::Mat smoothed;
  cv::GaussianBlur(signal, smoothed, cv::Size(0, 0), 1.0);
  const double background = median_of(pixels_of(smoothed));
  smoothed -= background;
  std::vector<float> deviations = pixels_of(smoothed);
  for (float& d : deviations) d = std::abs(d);
  const double floor = 1e-3 * full_scale_of(image, spec);  // a noiseless (synthetic) frame
  const double noise = std::max(floor, gaussian_sigma_per_mad * median_of(deviations));
  cv::Mat labels;
  std::vector<Candidate> found =
      candidates(smoothed, spec.min_contrast_sigma * noise, spec, labels);
  if (found.empty()) {
    char text[200];
    std::snprintf(text, sizeof text,
                  "no target: nothing stands %.0f sigma off the background (noise %.2f); is the "
                  "collimator in view and its source on?",
                  spec.min_contrast_sigma, noise);
    return refused(text);
  }
  const auto strongest =
      std::max_element(found.begin(), found.end(),
                       [](const Candidate& a, const Candidate& b) { return a.peak < b.peak; });
  const Candidate target = *strongest;
  std::erase_if(found, [&](const Candidate& c) { return c.peak < 0.25 * target.peak; });
  if (found.size() > 1) {
    std::string where;
    for (const Candidate& c : found) where += (where.empty() ? "" : " and ") + at(c.peak_at);
    return refused(std::to_string(found.size()) + " targets, at " + where +
                   ": the collimator shows one; a reflection or a second source is in view");
  }
  DetectionResult result;
  result.target.contrast = target.peak / noise;
  result.target.saturated_fraction = saturated_fraction(image, signal, target, spec);
  if (result.target.saturated_fraction > spec.max_saturated_fraction) {
    char text[200];
    std::snprintf(text, sizeof text,
                  "target saturated: %.0f%% of its core at full scale; lower the source's "
                  "temperature or the exposure",
                  100.0 * result.target.saturated_fraction);
    return refused(text);
  }
  // The centroid's weights: a spot's size, or a cross's bar thickness across and half its
  // length along.
  const double size = std::max(target.bounds.width, target.bounds.height);
  const double thickness =
      static_cast<double>(target.area) / (target.bounds.width + target.bounds.height);
  CentroidWindow w;
  w.across = std::max(1.0, spec.shape == TargetShape::cross ? thickness : size / 4.0);
  w.along = spec.shape == TargetShape::cross ? size / 2.0 : w.across;
  const double extent = spec.shape == TargetShape::cross ? w.along : 0.0;
  const int reach = static_cast<int>(std::ceil(extent + 4.0 * w.across));
  const cv::Rect image_rect(0, 0, signal.cols, signal.rows);
  cv::Point2d centre = target.peak_at;
  for (int i = 0; i < 100; ++i) {
    const cv::Point corner(static_cast<int>(std::lround(centre.x)) - reach,
                           static_cast<int>(std::lround(centre.y)) - reach);
    const cv::Rect window(corner, cv::Size(2 * reach + 1, 2 * reach + 1));
    if ((window & image_rect) != window)
      return refused("target at " + at(centre) +
                     " is too near the image's edge to find its centre; aim the rig so it lies "
                     "further in");
    cv::Mat local = signal(window) - local_background(signal, window);
    const cv::Point2d next =
        centroid_step(local, centre - cv::Point2d(window.tl()), w, {{0, 0}, window.size()}) +
        cv::Point2d(window.tl());
    const double moved = cv::norm(next - centre);
    centre = next;
    if (moved < 1e-5) break;
  }
  result.found = true;
  result.target.x = centre.x;
  result.target.y = centre.y;
  return result;
}

AveragedTarget average_detections(std::span<const TargetDetection> detections, double reject_px) {
  if (detections.empty()) throw std::invalid_argument("no detections to average");
  std::vector<float> xs;
  std::vector<float> ys;
  for (const TargetDetection& d : detections) {
    xs.push_back(static_cast<float>(d.x));
    ys.push_back(static_cast<float>(d.y));
  }
  const cv::Point2d median(median_of(xs), median_of(ys));
  std::vector<float> distances;
  for (const TargetDetection& d : detections)
    distances.push_back(static_cast<float>(cv::norm(cv::Point2d(d.x, d.y) - median)));
  const double limit = std::max(reject_px, 3.0 * gaussian_sigma_per_mad * median_of(distances));
  AveragedTarget averaged;
  cv::Point2d sum;
  for (std::size_t i = 0; i < detections.size(); ++i) {
    if (distances[i] > limit) {
      ++averaged.frames_rejected;
      continue;
    }
    sum += cv::Point2d(detections[i].x, detections[i].y);
    ++averaged.frames_used;
  }
  averaged.x = sum.x / averaged.frames_used;
  averaged.y = sum.y / averaged.frames_used;
  double square = 0.0;
  for (std::size_t i = 0; i < detections.size(); ++i)
    if (distances[i] <= limit)
      square += std::pow(cv::norm(cv::Point2d(detections[i].x, detections[i].y) -
                                  cv::Point2d(averaged.x, averaged.y)),
                         2);
  averaged.spread_px = std::sqrt(square / averaged.frames_used);
  return averaged;
}

}  // namespace rgbt::calibration
