// Per-frame cost of SGT and the baselines on a generated 640×480 RGB-T sequence, and of SGT while
// it has lost the target and searches the frame's tiles, in one run.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "eval/dataset.h"
#include "eval/sequence_images.h"
#include "eval/synthetic_sequence.h"
#include "tracker/registry.h"

namespace rgbt::eval {
namespace {

struct DecodedSequence {
  std::vector<FrameSet> frames;
  Box start;
};

const DecodedSequence& generated_sequence() {
  static const DecodedSequence sequence = [] {
    const std::filesystem::path folder =
        std::filesystem::temp_directory_path() / "rgbt-bench-synthetic-640x480";
    SyntheticSequenceSpec spec;
    spec.width = 640;
    spec.height = 480;
    write_synthetic_sequence(folder, spec);
    const SequenceFiles files = find_sequence_files(folder);
    DecodedSequence decoded;
    for (std::size_t i = 0; i < files.frames(); ++i)
      decoded.frames.push_back(decode_frame(files, i));
    Protocol protocol = Protocol::rgbt234;
    decoded.start = initial_box(folder, load_sequence_truth(folder, protocol));
    return decoded;
  }();
  return sequence;
}

// One iteration = one update(); the tracker restarts from the first frame when the sequence ends.
void BM_TrackerUpdate(benchmark::State& state, const std::string& name) {
  const DecodedSequence& sequence = generated_sequence();
  std::unique_ptr<Tracker> tracker = make_tracker(name);
  std::size_t frame = 0;
  for (auto _ : state) {
    if (frame == 0) {
      state.PauseTiming();
      tracker->init(sequence.frames[0], sequence.start);
      state.ResumeTiming();
    }
    frame = (frame + 1) % sequence.frames.size();
    benchmark::DoNotOptimize(tracker->update(sequence.frames[frame]));
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// SGT tracking the sequence's first 20 frames (its usual evidence set by the first 10), then shown
// frames of noise the size of them: lost within 20, then every other frame one tile of the
// frame's search (docs/sgt.md, re-detection).
void BM_SgtUpdateWhileLost(benchmark::State& state) {
  const DecodedSequence& sequence = generated_sequence();
  std::unique_ptr<Tracker> tracker = make_tracker("sgt");
  tracker->init(sequence.frames[0], sequence.start);
  FrameSet noise{cv::Mat(sequence.frames[0].visible.size(), CV_8UC3),
                 cv::Mat(sequence.frames[0].infrared.size(), CV_8UC1)};
  cv::randu(noise.visible, 0, 256);
  cv::randu(noise.infrared, 0, 256);
  TrackResult last;
  for (std::size_t i = 1; i < 20; ++i) tracker->update(sequence.frames[i]);
  for (int i = 0; i < 20; ++i) last = tracker->update(noise);
  if (last.state != TrackState::lost) state.SkipWithError("SGT did not lose the target on noise");
  for (auto _ : state) benchmark::DoNotOptimize(tracker->update(noise));
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

BENCHMARK_CAPTURE(BM_TrackerUpdate, sgt, std::string("sgt"))->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SgtUpdateWhileLost)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrackerUpdate, sgt_pyramid, std::string("sgt-pyramid"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrackerUpdate, kcf, std::string("kcf"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrackerUpdate, kcf_t, std::string("kcf-t"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrackerUpdate, kcf_rgbt, std::string("kcf-rgbt"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrackerUpdate, csrt, std::string("csrt"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrackerUpdate, csrt_t, std::string("csrt-t"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrackerUpdate, csrt_rgbt, std::string("csrt-rgbt"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_TrackerUpdate, csrt_fused, std::string("csrt-fused"))
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rgbt::eval
