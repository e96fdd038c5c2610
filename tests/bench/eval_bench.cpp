// How long scoring takes: a whole RGBT234 run of one tracker, read from disk and scored.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "eval/report.h"

namespace rgbt::eval {
namespace {

const std::filesystem::path rgbt234 = std::filesystem::path(RGBT_SHARED_DATA) / "rgbt234";

// Ground truth, ADRNet's 234 result files and all metrics and attributes, from disk each time.
void BM_ScoreRgbt234FromDisk(benchmark::State& state) {
  if (!std::filesystem::is_directory(rgbt234)) {
    state.SkipWithError("shared data rgbt234 is not in this checkout");
    return;
  }
  for (auto _ : state) {
    const Dataset dataset = load_dataset(rgbt234);
    const TrackerResults results =
        load_tracker_results("ADRNet", rgbt234 / "results" / "ADRNet", dataset, false);
    benchmark::DoNotOptimize(score_tracker(dataset, results));
  }
}
BENCHMARK(BM_ScoreRgbt234FromDisk)->Unit(benchmark::kMillisecond);

// Scoring alone, with the files already read.
void BM_ScoreRgbt234InMemory(benchmark::State& state) {
  if (!std::filesystem::is_directory(rgbt234)) {
    state.SkipWithError("shared data rgbt234 is not in this checkout");
    return;
  }
  const Dataset dataset = load_dataset(rgbt234);
  const TrackerResults results =
      load_tracker_results("ADRNet", rgbt234 / "results" / "ADRNet", dataset, false);
  for (auto _ : state) benchmark::DoNotOptimize(score_tracker(dataset, results));
}
BENCHMARK(BM_ScoreRgbt234InMemory)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rgbt::eval
