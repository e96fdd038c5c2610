// `rgbt-rig eval`: scores result folders against a dataset and prints, writes and plots the scores.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/commands.h"
#include "base/atomic_file.h"
#include "eval/plots.h"
#include "eval/report.h"
#include "rig/session_folder.h"

namespace rgbt::app {

using rig::complete_frames;
using rig::is_session;

namespace {

struct EvalOptions {
  std::string dataset;
  std::string protocol;
  std::string attributes;
  std::string sequences;
  std::vector<std::string> results;
  std::string json;
  std::string plots;
  bool allow_missing = false;
};

void run_eval(const EvalOptions& options) {
  eval::DatasetOptions dataset_options;
  if (!options.protocol.empty())
    dataset_options.protocol = eval::protocol_from_string(options.protocol);
  if (!options.attributes.empty()) dataset_options.attributes = options.attributes;
  if (!options.sequences.empty()) dataset_options.sequences = options.sequences;
  dataset_options.first_frames = [](const std::filesystem::path& sequence) -> std::size_t {
    return is_session(sequence) ? complete_frames(sequence, "eval") : 0;
  };
  const eval::Dataset dataset = eval::load_dataset(options.dataset, dataset_options);

  std::vector<eval::TrackerReport> reports;
  for (const std::string& argument : options.results) {
    const auto [name, directory] = eval::parse_results_argument(argument);
    reports.push_back(eval::score_tracker(
        dataset, eval::load_tracker_results(name, directory, dataset, options.allow_missing)));
  }
  eval::rank(reports);
  std::cout << eval::to_string(dataset.protocol) << ": " << dataset.sequences.size()
            << " sequences in " << options.dataset << "\n";
  eval::print_table(std::cout, dataset.protocol, reports);
  if (!options.json.empty())
    base::write_file_atomically(options.json, eval::to_json(dataset.protocol, reports));
  if (!options.plots.empty()) {
    const auto written = eval::write_plots(options.plots, dataset.protocol, reports);
    std::cout << "plots: " << written.size() << " PNG files in " << options.plots << "\n";
  }
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto options = std::make_shared<EvalOptions>();
  CLI::App* eval = app.add_subcommand("eval", "Score trackers' results on a benchmark dataset");
  eval->add_option("--dataset", options->dataset, "Dataset folder (RGBT234, GTOT or LasHeR layout)")
      ->required();
  eval->add_option("--protocol", options->protocol, "rgbt234, gtot or lasher (default: detected)")
      ->check(CLI::IsMember({"rgbt234", "gtot", "lasher"}));
  eval->add_option("--attributes", options->attributes,
                   "Folder of <ATTR>.txt and SequencesName.txt (default: DATASET/attributes)");
  eval->add_option("--sequences", options->sequences, "File listing the sequences to score");
  eval->add_option("--results", options->results, "[NAME=]DIR of a tracker's result files")
      ->required();
  eval->add_option("--json", options->json, "Write the scores as JSON to this file");
  eval->add_option("--plots", options->plots, "Write precision and success plots (PNG) here");
  eval->add_flag("--allow-missing", options->allow_missing,
                 "Score the sequences that have results and report the others");
  eval->callback([options] { run_eval(*options); });
}

}  // namespace rgbt::app
