// Cost of one drift estimate on a 640×480 CCD and Y16 thermal pair, at full resolution (the rig
// loop's default) and at half, and of its largest stage; of registering one thermal frame onto the
// CCD; of moving one for the table's turn.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <opencv2/imgproc.hpp>

#include "calibration/alignment_estimator.h"
#include "calibration/thermal_registration.h"
#include "calibration/turn_compensation.h"
#include "rt/seeded_random.h"

namespace rgbt::calibration {
namespace {

constexpr int width = 640;
constexpr int height = 480;

// Random rectangles on a shaded background, the thermal frame inverted and moved by a few
// pixels: a scene with the edge density of a street.
struct Pair {
  cv::Mat visible;
  cv::Mat infrared;
};

Pair make_pair() {
  rt::SeededRandom random(5);
  cv::Mat scene(height, width, CV_8UC1, cv::Scalar(80));
  for (int i = 0; i < 120; ++i) {
    const cv::Point corner(static_cast<int>(random.uniform() * width),
                           static_cast<int>(random.uniform() * height));
    const cv::Point size(static_cast<int>(8 + random.uniform() * 60),
                         static_cast<int>(8 + random.uniform() * 60));
    cv::rectangle(scene, corner, corner + size, cv::Scalar(random.uniform() * 255), cv::FILLED);
  }
  cv::GaussianBlur(scene, scene, cv::Size(), 1.0);
  Pair pair;
  cv::cvtColor(scene, pair.visible, cv::COLOR_GRAY2BGR);
  const cv::Mat move = (cv::Mat_<double>(2, 3) << 1, 0, 3.4, 0, 1, -2.6);
  cv::Mat moved;
  cv::warpAffine(scene, moved, move, scene.size(), cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  moved.convertTo(pair.infrared, CV_16UC1, -20.0, 8000.0);
  return pair;
}

void estimate_at(benchmark::State& state, int decimation) {
  const Pair pair = make_pair();
  AlignmentEstimatorConfig config;
  config.width = width;
  config.height = height;
  config.decimation = decimation;
  AlignmentEstimator estimator(config);
  AlignmentShift shift;
  for (auto _ : state) {
    shift = estimator.estimate(pair.visible, pair.infrared);
    benchmark::DoNotOptimize(shift);
  }
  if (!shift.valid) state.SkipWithError(shift.reason);
  state.counters["dx"] = shift.dx;
  state.counters["dy"] = shift.dy;
}

// At half the size: a quarter of the work, with a scene-dependent bias (docs/calibration.md).
void BM_AlignmentEstimate(benchmark::State& state) { estimate_at(state, 2); }
BENCHMARK(BM_AlignmentEstimate)->Unit(benchmark::kMicrosecond);

// What the rig loop runs every Nth cycle by default.
void BM_AlignmentEstimateFullResolution(benchmark::State& state) { estimate_at(state, 1); }
BENCHMARK(BM_AlignmentEstimateFullResolution)->Unit(benchmark::kMicrosecond);

// The most one cycle of the rig loop carries of that estimate: its largest stage (the time
// reported), and how many cycles the estimate takes (`stages`, the frames' copy among them).
void BM_AlignmentEstimateLargestStage(benchmark::State& state) {
  const Pair pair = make_pair();
  AlignmentEstimatorConfig config;
  config.width = width;
  config.height = height;
  AlignmentEstimator estimator(config);
  int stages = 0;
  using Clock = std::chrono::steady_clock;
  for (auto _ : state) {
    Clock::duration largest{};
    Clock::time_point from = Clock::now();
    estimator.start(pair.visible, pair.infrared);
    stages = 1;
    for (bool done = false; !done; ++stages) {
      largest = std::max(largest, Clock::now() - from);
      from = Clock::now();
      done = estimator.advance();
    }
    largest = std::max(largest, Clock::now() - from);
    state.SetIterationTime(std::chrono::duration<double>(largest).count());
  }
  if (!estimator.result().valid) state.SkipWithError(estimator.result().reason);
  state.counters["stages"] = stages;
}
BENCHMARK(BM_AlignmentEstimateLargestStage)->UseManualTime()->Unit(benchmark::kMicrosecond);

// The capture thread's warp of one thermal frame, 8-bit and its raw 16-bit, by a similarity.
void BM_ThermalRegistration(benchmark::State& state) {
  const Pair pair = make_pair();
  cv::Mat grey;
  pair.infrared.convertTo(grey, CV_8UC1, 1.0 / 32.0);
  AlignmentModel model;
  model.matrix << 1.004, -0.006, -2.4, 0.006, 1.004, 1.1;
  const ThermalRegistration registration(model, {width, height}, {width, height});
  cv::Mat registered(grey.size(), CV_8UC1);
  cv::Mat registered16(grey.size(), CV_16UC1);
  for (auto _ : state) {
    registration.apply(grey, registered);
    registration.apply(pair.infrared, registered16);
    benchmark::DoNotOptimize(registered16.data);
  }
}
BENCHMARK(BM_ThermalRegistration)->Unit(benchmark::kMicrosecond);

// The thermal frame moved for the table's turn since its exposure, as the rig loop does every
// cycle: by 0.5° (a frame 16 ms older at 30°/s), and by none (exposed with the CCD frame).
void BM_PanCompensation(benchmark::State& state) {
  const Pair pair = make_pair();
  cv::Mat grey;
  pair.infrared.convertTo(grey, CV_8UC1, 1.0 / 32.0);
  cv::Mat moved(grey.size(), CV_8UC1);
  PanCompensation pan(width, 600.0);
  pan.turn(10.0, 10.0 + static_cast<double>(state.range(0)) / 10.0);
  for (auto _ : state) {
    pan.move(grey, moved);
    benchmark::DoNotOptimize(moved.data);
  }
}
BENCHMARK(BM_PanCompensation)->Arg(5)->Arg(0)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace rgbt::calibration
