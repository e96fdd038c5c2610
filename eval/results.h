// A tracker's result folder: one file per sequence, plain boxes or VOT reset-protocol trajectories.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "eval/box_file.h"
#include "eval/dataset.h"

namespace rgbt::eval {

// `<seq>.txt`, else `<anything>_<seq>.txt` (the shortest such name, so that "car" does not take
// "T_red_car.txt"); empty when there is none. Throws base::InputError naming both files when two
// could be the result: `<seq>.txt` beside a `<anything>_<seq>.txt`, or two shortest names.
std::filesystem::path find_result_file(const std::filesystem::path& directory,
                                       const std::string& sequence);

struct TrackerResults {
  std::string name;
  std::filesystem::path directory;
  std::map<std::string, std::vector<Box>> boxes;               // no-reset runs
  std::map<std::string, std::vector<ResultRow>> trajectories;  // reset-protocol runs
  // Per frame of a no-reset run, where the folder holds `confidence/<its result file's name>`.
  std::map<std::string, std::vector<double>> confidence;
  struct Skipped {
    std::string sequence;
    std::string reason;
  };
  std::vector<Skipped> skipped;  // with `allow_missing`: sequences left out, and why
};

// "NAME=DIR" or "DIR" (then named by the folder).
std::pair<std::string, std::filesystem::path> parse_results_argument(const std::string& argument);

// Reads every sequence's file. Trajectories come from files holding VOT codes, or from a
// `reset/` subfolder; confidences from a `confidence/` subfolder, one file per result file of the
// same name and with as many rows. A missing file or one with too few rows is an error unless
// `allow_missing`, which records the sequence as skipped instead.
TrackerResults load_tracker_results(const std::string& name, const std::filesystem::path& directory,
                                    const Dataset& dataset, bool allow_missing);

}  // namespace rgbt::eval
