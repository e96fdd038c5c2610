// Per-frame cost of SGT and the baselines on a generated 640×480 RGB-T sequence, in one run.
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

BENCHMARK_CAPTURE(BM_TrackerUpdate, sgt, std::string("sgt"))->Unit(benchmark::kMillisecond);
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
