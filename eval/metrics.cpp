// Per-frame errors and curves with each toolkit's conventions, reproduced to their published
// digits.
#include "eval/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace rgbt::eval {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

std::vector<double> steps(double first, double step, int count) {
  std::vector<double> values(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) values[static_cast<std::size_t>(i)] = first + step * i;
  return values;
}

// MATLAB's min and max skip NaN: a modality without a usable measure takes the other's.
double nan_min(double a, double b) {
  return std::isnan(a) ? b : (std::isnan(b) ? a : std::min(a, b));
}
double nan_max(double a, double b) {
  return std::isnan(a) ? b : (std::isnan(b) ? a : std::max(a, b));
}

// RGBT234 and GTOT put the centre at x + w/2; LasHeR at x + (w - 1)/2.
double centre_offset(Protocol protocol, double size) {
  return protocol == Protocol::lasher ? (size - 1.0) / 2.0 : size / 2.0;
}

double centre_error(Protocol protocol, const Box& result, const Box& truth) {
  const double dx =
      (result.x + centre_offset(protocol, result.w)) - (truth.x + centre_offset(protocol, truth.w));
  const double dy =
      (result.y + centre_offset(protocol, result.h)) - (truth.y + centre_offset(protocol, truth.h));
  return std::hypot(dx, dy);
}

// Each centre is divided by the truth's size before the difference: LasHeR's toolkit does it in
// that order, and frames at exactly 0.2 fall on the same side only then.
double normalized_error(Protocol protocol, const Box& result, const Box& truth) {
  const double dx = (result.x + centre_offset(protocol, result.w)) / truth.w -
                    (truth.x + centre_offset(protocol, truth.w)) / truth.w;
  const double dy = (result.y + centre_offset(protocol, result.h)) / truth.h -
                    (truth.y + centre_offset(protocol, truth.h)) / truth.h;
  return std::sqrt(dx * dx + dy * dy);
}

// LasHeR's toolkit starts from the ground truth and holds the last usable box over bad rows.
std::vector<Box> lasher_results(const SequenceTruth& truth, const std::vector<Box>& results,
                                std::size_t frames) {
  std::vector<Box> held(results.begin(), results.begin() + static_cast<std::ptrdiff_t>(frames));
  if (!held.empty()) held[0] = truth.visible[0];
  for (std::size_t i = 1; i < held.size(); ++i) {
    const Box& r = held[i];
    if (!is_finite(r) || r.w <= 0.0 || r.h <= 0.0) held[i] = held[i - 1];
  }
  return held;
}

bool precision_hit(Protocol protocol, double error, double threshold) {
  return protocol == Protocol::gtot ? error < threshold : error <= threshold;
}

double summarise_success(Protocol protocol, const std::vector<double>& success) {
  if (protocol != Protocol::gtot) {
    return std::accumulate(success.begin(), success.end(), 0.0) /
           static_cast<double>(success.size());
  }
  const std::vector<double>& x = success_thresholds(protocol);
  double area = 0.0;
  for (std::size_t i = 1; i < x.size(); ++i)
    area += (x[i] - x[i - 1]) * (success[i] + success[i - 1]) / 2.0;
  return area;
}

double value_at(const std::vector<double>& curve, const std::vector<double>& thresholds, double t) {
  for (std::size_t i = 0; i < thresholds.size(); ++i) {
    if (std::abs(thresholds[i] - t) < 1e-9) return curve[i];
  }
  return nan;
}

Score summarise(Protocol protocol, std::size_t frames, Curves curves) {
  Score score;
  score.frames = frames;
  const double pr_threshold = protocol == Protocol::gtot ? 5.0 : 20.0;
  score.pr = value_at(curves.precision, precision_thresholds(), pr_threshold);
  score.npr = value_at(curves.normalized_precision, normalized_precision_thresholds(), 0.2);
  score.sr = summarise_success(protocol, curves.success);
  score.curves = std::move(curves);
  return score;
}

std::vector<double> divided(const std::vector<double>& hits, double frames) {
  std::vector<double> fractions(hits.size());
  for (std::size_t i = 0; i < hits.size(); ++i) fractions[i] = frames > 0 ? hits[i] / frames : 0.0;
  return fractions;
}

void accumulate_into(std::vector<double>& sum, const std::vector<double>& add) {
  if (sum.empty()) sum.assign(add.size(), 0.0);
  for (std::size_t i = 0; i < add.size(); ++i) sum[i] += add[i];
}

}  // namespace

std::vector<const Box*> valid_truths(const SequenceTruth& truth, std::size_t frame) {
  std::vector<const Box*> boxes;
  for (const std::vector<Box>* modality : {&truth.visible, &truth.infrared}) {
    if (frame < modality->size() && is_valid((*modality)[frame])) {
      boxes.push_back(&(*modality)[frame]);
    }
  }
  return boxes;
}

double overlap_with_truth(const SequenceTruth& truth, std::size_t frame, const Box& box) {
  double best = nan;
  for (const Box* gt : valid_truths(truth, frame)) best = nan_max(best, overlap(box, *gt));
  return best;
}

const std::vector<double>& precision_thresholds() {
  static const std::vector<double> thresholds = steps(0.0, 1.0, 51);
  return thresholds;
}

const std::vector<double>& normalized_precision_thresholds() {
  static const std::vector<double> thresholds = steps(0.0, 0.01, 51);
  return thresholds;
}

const std::vector<double>& success_thresholds(Protocol protocol) {
  static const std::vector<double> coarse = steps(0.0, 0.05, 21);
  static const std::vector<double> fine = steps(0.0, 0.02, 51);
  return protocol == Protocol::gtot ? fine : coarse;
}

FrameMeasures measure_frames(Protocol protocol, const SequenceTruth& truth,
                             const std::vector<Box>& results) {
  const std::size_t frames = std::min(results.size(), truth.frames());
  const std::vector<Box> scored =
      protocol == Protocol::lasher
          ? lasher_results(truth, results, frames)
          : std::vector<Box>(results.begin(),
                             results.begin() + static_cast<std::ptrdiff_t>(frames));
  FrameMeasures m;
  m.centre_error.resize(frames);
  m.normalized_error.resize(frames);
  m.overlap.resize(frames);
  for (std::size_t i = 0; i < frames; ++i) {
    const std::vector<const Box*> truths = valid_truths(truth, i);
    if (truths.empty()) {
      // An absent target counts as a hit for precision and a miss for success.
      m.centre_error[i] = m.normalized_error[i] = m.overlap[i] = -1.0;
      continue;
    }
    double error = nan;
    double normalized = nan;
    double best_overlap = nan;
    for (const Box* gt : truths) {
      error = nan_min(error, centre_error(protocol, scored[i], *gt));
      normalized = nan_min(normalized, normalized_error(protocol, scored[i], *gt));
      best_overlap = nan_max(best_overlap, overlap(scored[i], *gt));
    }
    m.centre_error[i] = error;
    m.normalized_error[i] = normalized;
    m.overlap[i] = best_overlap;
  }
  return m;
}

SequenceCurves count_hits(Protocol protocol, const FrameMeasures& measures) {
  SequenceCurves curves;
  curves.frames = measures.overlap.size();
  const auto count = [&](const std::vector<double>& values, const std::vector<double>& thresholds,
                         auto hit) {
    std::vector<double> hits(thresholds.size(), 0.0);
    for (std::size_t t = 0; t < thresholds.size(); ++t) {
      hits[t] = static_cast<double>(std::count_if(values.begin(), values.end(),
                                                  [&](double v) { return hit(v, thresholds[t]); }));
    }
    return hits;
  };
  curves.precision_hits = count(measures.centre_error, precision_thresholds(),
                                [&](double e, double t) { return precision_hit(protocol, e, t); });
  curves.normalized_precision_hits =
      count(measures.normalized_error, normalized_precision_thresholds(),
            [&](double e, double t) { return precision_hit(protocol, e, t); });
  curves.success_hits = count(measures.overlap, success_thresholds(protocol),
                              [](double o, double t) { return o > t; });
  return curves;
}

Score score_sequence(Protocol protocol, const SequenceCurves& curves) {
  const double frames = static_cast<double>(curves.frames);
  return summarise(protocol, curves.frames,
                   Curves{divided(curves.precision_hits, frames),
                          divided(curves.normalized_precision_hits, frames),
                          divided(curves.success_hits, frames)});
}

Score score_sequences(Protocol protocol, const std::vector<const SequenceCurves*>& sequences) {
  Curves sum;
  std::size_t frames = 0;
  SequenceCurves pooled;
  for (const SequenceCurves* s : sequences) {
    frames += s->frames;
    if (protocol == Protocol::gtot) {
      accumulate_into(pooled.precision_hits, s->precision_hits);
      accumulate_into(pooled.normalized_precision_hits, s->normalized_precision_hits);
      accumulate_into(pooled.success_hits, s->success_hits);
      continue;
    }
    const Score one = score_sequence(protocol, *s);
    accumulate_into(sum.precision, one.curves.precision);
    accumulate_into(sum.normalized_precision, one.curves.normalized_precision);
    accumulate_into(sum.success, one.curves.success);
  }
  if (protocol == Protocol::gtot) {
    pooled.frames = frames;
    return score_sequence(protocol, pooled);
  }
  const double n = static_cast<double>(sequences.size());
  for (std::vector<double>* curve : {&sum.precision, &sum.normalized_precision, &sum.success}) {
    for (double& v : *curve) v /= n;
  }
  return summarise(protocol, frames, std::move(sum));
}

}  // namespace rgbt::eval
