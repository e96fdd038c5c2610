// Every tracker the rig can run, by name: SGT and the OpenCV baselines.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tracker/baselines/opencv_trackers.h"
#include "tracker/tracker.h"

namespace rgbt {

// "sgt", its ablations ("sgt-seed-weights", "sgt-equal-bands", "sgt-no-gate"), whole graph
// solves ("sgt-whole-solves") and the paper's pyramid of sizes ("sgt-pyramid"), then the
// baselines'.
const std::vector<std::string>& tracker_names();

// Throws std::invalid_argument "unknown tracker "NAME" (known: …)", every name of tracker_names()
// listed, unless `name` is one of them.
void check_tracker_name(const std::string& name);

// Throws as check_tracker_name does for an unknown name.
std::unique_ptr<Tracker> make_tracker(const std::string& name,
                                      const baselines::BaselineOptions& options = {});

}  // namespace rgbt
