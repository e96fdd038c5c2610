// Finds and reads result files for each sequence of a dataset, refusing short or missing ones.
#include "eval/results.h"

#include "base/input_error.h"

namespace rgbt::eval {
namespace fs = std::filesystem;
namespace {

// The RGBT234 toolkit scores min(len) frames because published results of orangeman1 stop one
// frame short of its ground truth; a larger shortfall is a truncated result.
constexpr std::size_t tolerated_missing_rows = 1;

void check_length(const fs::path& file, std::size_t rows, std::size_t frames) {
  if (rows + tolerated_missing_rows < frames) {
    throw base::InputError(file, 0,
                           "too few rows: " + std::to_string(rows) + " for " +
                               std::to_string(frames) + " ground-truth frames");
  }
}

// A run's confidences, where it wrote them: one per box.
std::vector<double> read_confidence(const fs::path& file, std::size_t rows) {
  std::vector<double> confidence = read_confidences(file);
  if (confidence.size() != rows)
    throw base::InputError(file, 0,
                           "has " + std::to_string(confidence.size()) + " confidences for " +
                               std::to_string(rows) + " result rows");
  return confidence;
}

}  // namespace

fs::path find_result_file(const fs::path& directory, const std::string& sequence) {
  const fs::path exact = directory / (sequence + ".txt");
  const std::string suffix = "_" + sequence + ".txt";
  fs::path best;
  fs::path tied;  // another match as short as the best
  for (const fs::directory_entry& entry : fs::directory_iterator(directory)) {
    const std::string file = entry.path().filename().string();
    const bool matches = file.size() > suffix.size() &&
                         file.compare(file.size() - suffix.size(), suffix.size(), suffix) == 0;
    if (!matches) continue;
    const std::size_t best_size = best.filename().string().size();
    if (best.empty() || file.size() < best_size) {
      best = entry.path();
      tied.clear();
    } else if (file.size() == best_size) {
      tied = entry.path();
    }
  }
  // Two files that could each be the sequence's result: scoring either would be a guess.
  const bool has_exact = fs::is_regular_file(exact);
  const fs::path& other = has_exact ? best : tied;
  if (!other.empty())
    throw base::InputError(directory, 0,
                           "both " + (has_exact ? exact : best).filename().string() + " and " +
                               other.filename().string() + " could be the result for " + sequence +
                               ": keep one");
  return has_exact ? exact : best;
}

std::pair<std::string, fs::path> parse_results_argument(const std::string& argument) {
  const std::size_t equals = argument.find('=');
  if (equals != std::string::npos) {
    return {argument.substr(0, equals), fs::path(argument.substr(equals + 1))};
  }
  fs::path directory(argument);
  const fs::path named = directory.filename().empty() ? directory.parent_path() : directory;
  return {named.filename().string(), directory};
}

TrackerResults load_tracker_results(const std::string& name, const fs::path& directory,
                                    const Dataset& dataset, bool allow_missing) {
  if (!fs::is_directory(directory)) throw base::InputError(directory, 0, "result folder not found");
  TrackerResults results{name, directory, {}, {}, {}, {}};
  const fs::path reset = directory / "reset";
  for (const SequenceTruth& truth : dataset.sequences) {
    try {
      const fs::path file = find_result_file(directory, truth.name);
      const fs::path reset_file =
          fs::is_directory(reset) ? find_result_file(reset, truth.name) : fs::path();
      if (file.empty() && reset_file.empty()) {
        throw base::InputError(directory, 0,
                               "no result for sequence " + truth.name + " (expected " + truth.name +
                                   ".txt or *_" + truth.name + ".txt)");
      }
      for (const fs::path& path : {file, reset_file}) {
        if (path.empty()) continue;
        std::vector<ResultRow> rows = read_result_rows(
            path, dataset.protocol == Protocol::lasher ? Sizes::any : Sizes::non_negative);
        check_length(path, rows.size(), truth.frames());
        if (is_trajectory(rows) || path == reset_file) {
          results.trajectories[truth.name] = std::move(rows);
        } else {
          std::vector<Box>& boxes = results.boxes[truth.name];
          for (const ResultRow& row : rows) boxes.push_back(row.box);
          const fs::path confidence = directory / "confidence" / path.filename();
          if (fs::exists(confidence))
            results.confidence[truth.name] = read_confidence(confidence, boxes.size());
        }
      }
    } catch (const base::InputError& error) {
      if (!allow_missing) throw;
      results.skipped.push_back({truth.name, error.what()});
    }
  }
  return results;
}

}  // namespace rgbt::eval
