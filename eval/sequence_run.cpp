// The dataset runner's inner loop: feed frames, collect boxes, apply the reset protocol, time
// steps.
#include "eval/sequence_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>

#include "eval/metrics.h"
#include "rt/latency_histogram.h"

namespace rgbt::eval {
namespace {

using Kind = ResultRow::Kind;

template <typename Step>
auto timed(std::vector<double>& step_ms, Step&& step) {
  const auto begin = std::chrono::steady_clock::now();
  auto result = step();
  const auto end = std::chrono::steady_clock::now();
  step_ms.push_back(std::chrono::duration<double, std::milli>(end - begin).count());
  return result;
}

// The ground truth a re-initialisation uses: the visible box, else the infrared one.
std::optional<Box> truth_box(const SequenceTruth& truth, std::size_t frame) {
  const std::vector<const Box*> truths = valid_truths(truth, frame);
  if (truths.empty()) return std::nullopt;
  return *truths.front();
}

}  // namespace

SequenceRun run_without_resets(Tracker& tracker, const FrameSource& frames, std::size_t count,
                               const Box& start) {
  SequenceRun run;
  run.rows.reserve(count);
  run.step_ms.reserve(count);
  run.confidence.reserve(count);
  run.states.reserve(count);
  if (tracker.learned_weights()) run.weights.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    if (i == 0) {
      timed(run.step_ms, [&] {
        tracker.init(frames(0), start);
        return 0;
      });
      run.rows.push_back({Kind::box, start});
      run.confidence.push_back(1.0);
      run.states.push_back(TrackState::tracking);
    } else {
      const TrackResult result = timed(run.step_ms, [&] { return tracker.update(frames(i)); });
      run.rows.push_back({Kind::box, result.box});
      run.confidence.push_back(result.confidence);
      run.states.push_back(result.state);
    }
    if (const std::optional<LearnedWeights> learned = tracker.learned_weights())
      run.weights.push_back(*learned);
  }
  return run;
}

SequenceRun run_with_resets(Tracker& tracker, const FrameSource& frames, std::size_t count,
                            const Box& start, const SequenceTruth& truth) {
  SequenceRun run;
  run.rows.reserve(count);
  std::optional<Box> reinit_on = start;
  std::size_t reinit_at = 0;
  for (std::size_t i = 0; i < count; ++i) {
    if (i < reinit_at) {
      run.rows.push_back({Kind::skipped, {}});
      continue;
    }
    if (reinit_on) {
      timed(run.step_ms, [&] {
        tracker.init(frames(i), *reinit_on);
        return 0;
      });
      run.rows.push_back({Kind::initialised, {}});
      reinit_on.reset();
      continue;
    }
    const TrackResult result = timed(run.step_ms, [&] { return tracker.update(frames(i)); });
    const double o = overlap_with_truth(truth, i, result.box);
    if (!std::isnan(o) && o <= 0.0) {
      ++run.failures;
      run.rows.push_back({Kind::failure, {}});
      // Re-initialise on the first frame from the delay on whose ground truth holds the target.
      reinit_at = i + reinit_delay;
      while (reinit_at < count && !truth_box(truth, reinit_at)) ++reinit_at;
      if (reinit_at < count) reinit_on = truth_box(truth, reinit_at);
      continue;
    }
    run.rows.push_back({Kind::box, result.box});
  }
  return run;
}

StepTiming summarise_timing(const std::vector<double>& step_ms) {
  if (step_ms.empty()) return {};
  std::vector<double> sorted = step_ms;
  std::sort(sorted.begin(), sorted.end());
  const double total = std::accumulate(sorted.begin(), sorted.end(), 0.0);
  // Nearest rank, the convention of every figure the rig reports (rt/latency_histogram.h).
  const auto rank = static_cast<std::size_t>(rt::nearest_rank(0.99, sorted.size()));
  StepTiming timing;
  timing.mean_ms = total / static_cast<double>(sorted.size());
  timing.p99_ms = sorted[rank - 1];
  timing.fps = total > 0.0 ? 1000.0 * static_cast<double>(sorted.size()) / total : 0.0;
  return timing;
}

}  // namespace rgbt::eval
