// `rgbt-rig demo`: the embedded default job — track and score generated and shared RGB-T sequences.
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/tracking_job.h"
#include "base/atomic_file.h"
#include "eval/plots.h"
#include "eval/report.h"
#include "eval/sequence_images.h"
#include "eval/synthetic_sequence.h"
#include "tracker/registry.h"

namespace rgbt::app {
namespace fs = std::filesystem;
namespace {

struct DemoOptions {
  std::string out = "rgbt-demo";
  std::string data = RGBT_DEFAULT_DATA;
};

// A group of sequences scored together; trackers that cannot read its modalities sit it out.
struct SequenceGroup {
  std::string name;
  std::vector<fs::path> sequences;
  bool has_infrared = true;
};

std::vector<SequenceGroup> demo_groups(const DemoOptions& options) {
  const fs::path generated = fs::path(options.out) / "sequences";
  SequenceGroup rgbt{"rgbt", {}, true};
  for (const std::uint32_t seed : {1u, 2u}) {
    const fs::path sequence = generated / ("synthetic-" + std::to_string(seed));
    eval::SyntheticSequenceSpec spec;
    spec.seed = seed;
    spec.infrared_dx = static_cast<int>(seed) + 1;
    eval::write_synthetic_sequence(sequence, spec);
    rgbt.sequences.push_back(sequence);
  }
  const fs::path data(options.data);
  std::vector<SequenceGroup> groups;
  for (const char* tno : {"tno/tno_duine", "tno/tno_tree"}) {
    if (fs::is_directory(data / tno)) rgbt.sequences.push_back(data / tno);
  }
  groups.push_back(rgbt);
  if (fs::is_directory(data / "sequences/vot15_car1")) {
    groups.push_back({"rgb", {data / "sequences/vot15_car1"}, false});
  }
  return groups;
}

void write_scores(const fs::path& out, eval::Protocol protocol,
                  const std::vector<eval::TrackerReport>& reports) {
  base::write_file_atomically(out / "scores.json", eval::to_json(protocol, reports));
  const auto plots = eval::write_plots(out / "plots", protocol, reports);
  std::cout << "scores: " << (out / "scores.json").string() << ", plots: " << plots.size()
            << " PNG files in " << (out / "plots").string() << "\n";
}

bool can_run(const std::string& tracker, const SequenceGroup& group) {
  const Modalities uses = make_tracker(tracker)->uses();
  return uses.visible || group.has_infrared;
}

void run_group(const SequenceGroup& group, const fs::path& out) {
  eval::Dataset dataset;
  for (const fs::path& sequence : group.sequences) {
    dataset.sequences.push_back(eval::load_rgbt234_sequence(sequence));
  }
  std::cout << "\n== " << group.name << ": " << dataset.sequences.size() << " sequences ==\n";
  std::vector<eval::TrackerReport> reports;
  for (const std::string& tracker : tracker_names()) {
    if (!can_run(tracker, group)) continue;
    const fs::path results = out / "results" / tracker;
    double frames = 0.0;
    double seconds = 0.0;
    for (const fs::path& sequence : group.sequences) {
      for (const bool reset : {false, true}) {
        TrackingJob job;
        job.tracker = tracker;
        job.sequence = sequence;
        job.reset_protocol = reset;
        const TrackingOutcome outcome = run_tracking_job(job);
        const fs::path file = (reset ? results / "reset" : results) / (outcome.sequence + ".txt");
        eval::write_result_rows(file, outcome.run.rows);
        frames += static_cast<double>(outcome.run.step_ms.size());
        seconds +=
            static_cast<double>(outcome.run.step_ms.size()) * outcome.timing.mean_ms / 1000.0;
      }
    }
    std::cout << std::left << std::setw(12) << tracker << std::right << std::fixed
              << std::setprecision(1) << std::setw(8) << frames / seconds << " fps\n";
    reports.push_back(
        eval::score_tracker(dataset, eval::load_tracker_results(tracker, results, dataset, false)));
  }
  eval::rank(reports);
  eval::print_table(std::cout, dataset.protocol, reports);
  write_scores(out, dataset.protocol, reports);
}

// The published trackers' results in shared data, scored as the official toolkits score them.
void score_references(const fs::path& data, const fs::path& out) {
  struct Reference {
    const char* dataset;
    std::vector<const char*> trackers;
  };
  const std::vector<Reference> references = {
      {"rgbt234", {"ADRNet"}}, {"gtot", {"MANet++", "CAT"}}, {"lasher", {"mfDiMP"}}};
  for (const Reference& reference : references) {
    if (!fs::is_directory(data / reference.dataset)) continue;
    const eval::Dataset dataset = eval::load_dataset(data / reference.dataset);
    std::vector<eval::TrackerReport> reports;
    for (const char* tracker : reference.trackers) {
      const fs::path results = data / reference.dataset / "results" / tracker;
      reports.push_back(eval::score_tracker(
          dataset, eval::load_tracker_results(tracker, results, dataset, false)));
    }
    std::cout << "\n== published results on " << reference.dataset << " ==\n";
    eval::print_table(std::cout, dataset.protocol, reports);
    write_scores(out / reference.dataset, dataset.protocol, reports);
  }
}

void run_demo(const DemoOptions& options) {
  const fs::path out(options.out);
  const bool shared = fs::is_directory(options.data);
  std::cout << "demo: sequences, results, scores and plots go to " << out.string() << "\n";
  if (!shared)
    std::cout << "demo: no shared data at " << options.data << ": generated sequences only\n";
  for (const SequenceGroup& group : demo_groups(options)) run_group(group, out / group.name);
  if (shared) score_references(options.data, out / "published");
}

}  // namespace

void add_demo_command(CLI::App& app) {
  auto options = std::make_shared<DemoOptions>();
  CLI::App* demo = app.add_subcommand(
      "demo", "Track and score generated RGB-T sequences (and shared data when present)");
  demo->add_option("--out", options->out, "Folder for sequences, results, scores and plots")
      ->capture_default_str();
  demo->add_option("--data", options->data, "Shared real data (skipped when absent)")
      ->capture_default_str();
  demo->callback([options] { run_demo(*options); });
}

}  // namespace rgbt::app
