// `rgbt-rig track`: runs a tracker on one sequence, or on every sequence of a dataset in parallel.
#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <mutex>
#include <thread>

#include "app/commands.h"
#include "app/tracking_job.h"
#include "app/weight_maps.h"
#include "base/atomic_file.h"
#include "base/json.h"
#include "eval/results.h"
#include "eval/sequence_images.h"
#include "tracker/registry.h"
#include "tracker/track_state.h"

namespace rgbt::app {
namespace fs = std::filesystem;
namespace {

struct TrackOptions {
  std::string tracker = "csrt-rgbt";
  std::string sequence;
  std::string dataset;
  std::string results;
  std::string out;
  std::string json;
  std::string weights;
  std::string shard;
  std::string protocol = "no-reset";
  std::size_t frames = 0;
  unsigned jobs = 1;
  bool resume = false;
  float kcf_detect_threshold = baselines::BaselineOptions{}.kcf_detect_threshold;
};

TrackingJob job_for(const TrackOptions& options, const fs::path& sequence, bool preload) {
  TrackingJob job;
  job.tracker = options.tracker;
  job.sequence = sequence;
  job.max_frames = options.frames;
  job.reset_protocol = options.protocol == "reset";
  job.preload = preload;
  job.options.kcf_detect_threshold = options.kcf_detect_threshold;
  return job;
}

// "modality_weights":[[v,t],…], one pair per frame, for a tracker that learns them.
std::string modality_weights_json(const std::vector<LearnedWeights>& weights) {
  std::string json = "\"modality_weights\":[";
  for (std::size_t i = 0; i < weights.size(); ++i) {
    json += (i > 0 ? ",[" : "[") + base::json_number(weights[i].modalities[0]) + "," +
            base::json_number(weights[i].modalities[1]) + "]";
  }
  return json + "]";
}

// "confidence":[…],"state":[…], one of each per frame.
std::string loss_awareness_json(const eval::SequenceRun& run) {
  std::string confidence = "\"confidence\":[";
  std::string state = "\"state\":[";
  for (std::size_t i = 0; i < run.confidence.size(); ++i) {
    confidence += (i > 0 ? "," : "") + base::json_number(run.confidence[i]);
    state += (i > 0 ? ",\"" : "\"") + std::string(track_state_name(run.states[i])) + "\"";
  }
  return confidence + "]," + state + "]";
}

// DIR/00001w.png…: each frame's box under its patch weights.
void write_weight_maps(const TrackOptions& options, const TrackingOutcome& outcome) {
  if (outcome.run.weights.empty())
    throw std::invalid_argument("--weights: " + options.tracker + " learns no patch weights");
  fs::create_directories(options.weights);
  const eval::SequenceFiles files = eval::find_sequence_files(options.sequence);
  for (std::size_t i = 0; i < outcome.run.weights.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "%05zuw.png", i + 1);
    write_weight_map(fs::path(options.weights) / name, eval::decode_frame(files, i),
                     outcome.run.rows[i].box, outcome.run.weights[i].patches);
  }
}

void track_one(const TrackOptions& options) {
  const TrackingOutcome outcome = run_tracking_job(job_for(options, options.sequence, true));
  if (!options.out.empty()) eval::write_result_rows(options.out, outcome.run.rows);
  if (!options.weights.empty()) write_weight_maps(options, outcome);
  std::string json = "{\"tracker\":" + base::json_string(options.tracker) +
                     ",\"sequence\":" + base::json_string(outcome.sequence) +
                     ",\"frames\":" + std::to_string(outcome.run.rows.size()) +
                     ",\"fps\":" + base::json_number(outcome.timing.fps) +
                     ",\"mean_ms\":" + base::json_number(outcome.timing.mean_ms) +
                     ",\"p99_ms\":" + base::json_number(outcome.timing.p99_ms);
  const std::string scores = score_members_json(outcome);
  json += scores.empty() ? "" : "," + scores;
  std::cout << json << "}\n";
  // The per-frame weights go to the file only: a long sequence's would flood the terminal.
  if (!options.json.empty()) {
    const bool weighs = !outcome.run.weights.empty();
    const std::string per_frame =
        outcome.run.confidence.empty() ? "" : "," + loss_awareness_json(outcome.run);
    base::write_file_atomically(
        options.json, json + per_frame +
                          (weighs ? "," + modality_weights_json(outcome.run.weights) : "") + "}\n");
  }
}

// "K/N" with 1 <= K <= N: this run takes every N-th sequence, starting at the K-th.
std::pair<std::size_t, std::size_t> parse_shard(const std::string& shard) {
  if (shard.empty()) return {1, 1};
  const std::size_t slash = shard.find('/');
  std::size_t k = 0;
  std::size_t n = 0;
  try {
    if (slash == std::string::npos) throw std::invalid_argument("");
    k = std::stoul(shard.substr(0, slash));
    n = std::stoul(shard.substr(slash + 1));
  } catch (const std::exception&) {
    throw std::invalid_argument("--shard expects K/N, got \"" + shard + "\"");
  }
  if (n == 0 || k == 0 || k > n)
    throw std::invalid_argument("--shard K/N needs 1 <= K <= N, got " + shard);
  return {k, n};
}

class ProgressBar {
 public:
  explicit ProgressBar(std::size_t total) : total_(total) {}

  void done(const std::string& sequence, const std::string& failure) {
    const std::lock_guard lock(mutex_);
    ++finished_;
    if (!failure.empty()) std::cerr << "\r\033[K" << sequence << ": " << failure << "\n";
    const std::size_t width = 30;
    const std::size_t filled = total_ > 0 ? width * finished_ / total_ : width;
    std::cerr << "\r[" << std::string(filled, '#') << std::string(width - filled, '.') << "] "
              << finished_ << "/" << total_ << " " << sequence << "\033[K" << std::flush;
    if (finished_ == total_) std::cerr << "\n";
  }

 private:
  std::mutex mutex_;
  std::size_t total_;
  std::size_t finished_ = 0;
};

void track_dataset(const TrackOptions& options) {
  if (options.results.empty()) throw std::invalid_argument("--dataset needs --results DIR");
  const eval::Dataset dataset = eval::load_dataset(options.dataset);
  const auto [k, n] = parse_shard(options.shard);
  std::vector<const eval::SequenceTruth*> todo;
  for (std::size_t i = k - 1; i < dataset.sequences.size(); i += n) {
    const eval::SequenceTruth& truth = dataset.sequences[i];
    const bool done = fs::is_regular_file(fs::path(options.results) / (truth.name + ".txt"));
    if (!(options.resume && done)) todo.push_back(&truth);
  }
  std::cerr << "track: " << options.tracker << " on " << todo.size() << " of "
            << dataset.sequences.size() << " sequences (shard " << k << "/" << n << ")\n";
  ProgressBar progress(todo.size());
  std::atomic<std::size_t> next = 0;
  std::atomic<int> failed = 0;
  const auto worker = [&] {
    for (std::size_t i = next++; i < todo.size(); i = next++) {
      const eval::SequenceTruth& truth = *todo[i];
      std::string failure;
      try {
        const TrackingOutcome outcome = run_tracking_job(job_for(options, truth.directory, false));
        const std::string file = truth.name + ".txt";
        // The confidences first: the result file is what --resume takes for a finished sequence.
        if (!outcome.run.confidence.empty()) {
          fs::create_directories(fs::path(options.results) / "confidence");
          eval::write_confidences(fs::path(options.results) / "confidence" / file,
                                  outcome.run.confidence);
        }
        eval::write_result_rows(fs::path(options.results) / file, outcome.run.rows);
      } catch (const std::exception& error) {
        failure = error.what();
        ++failed;
      }
      progress.done(truth.name, failure);
    }
  };
  std::vector<std::jthread> workers;
  for (unsigned j = 0; j < std::max(1u, options.jobs); ++j) workers.emplace_back(worker);
  workers.clear();
  if (failed > 0) {
    throw std::runtime_error(std::to_string(failed.load()) + " sequences failed (see above)");
  }
}

}  // namespace

void add_track_command(CLI::App& app) {
  auto options = std::make_shared<TrackOptions>();
  CLI::App* track = app.add_subcommand("track", "Run a tracker on a sequence or a whole dataset");
  track->add_option("--tracker", options->tracker, "Tracker name")
      ->check(CLI::IsMember(tracker_names()))
      ->capture_default_str();
  auto* sequence = track->add_option("--sequence", options->sequence, "One sequence folder");
  auto* dataset = track->add_option("--dataset", options->dataset, "A dataset folder of sequences");
  sequence->excludes(dataset);
  track->add_option("--frames", options->frames, "Track only the first N frames")
      ->check(within(sequence_frames));
  track->add_option("--out", options->out, "With --sequence: write one x,y,w,h line per frame");
  track->add_option("--json", options->json,
                    "With --sequence: write the timing, the scores and, for sgt, each frame's "
                    "modality weights");
  track->add_option("--weights", options->weights,
                    "With --sequence and sgt: write each frame's patch weights over its box as "
                    "DIR/00001w.png…");
  track->add_option("--results", options->results, "With --dataset: folder for <seq>.txt files");
  track->add_option("--jobs", options->jobs, "Sequences tracked in parallel")
      ->capture_default_str()
      ->check(within(parallel_jobs));
  track->add_option("--shard", options->shard, "K/N: take every N-th sequence from the K-th");
  track->add_flag("--resume", options->resume, "Skip sequences whose result file exists");
  track->add_option("--protocol", options->protocol, "no-reset, or reset (VOT's supervised runs)")
      ->check(CLI::IsMember({"no-reset", "reset"}))
      ->capture_default_str();
  track
      ->add_option("--kcf-detect-threshold", options->kcf_detect_threshold,
                   "KCF's detection threshold: under it KCF holds its box")
      ->capture_default_str();
  track->callback([options, sequence, dataset] {
    if (sequence->count() > 0) return track_one(*options);
    if (dataset->count() > 0) return track_dataset(*options);
    throw std::invalid_argument("track needs --sequence DIR or --dataset DIR");
  });
}

}  // namespace rgbt::app
