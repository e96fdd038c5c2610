// Every tracker the rig can run, by name: SGT and the OpenCV baselines.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tracker/baselines/opencv_trackers.h"
#include "tracker/tracker.h"

namespace rgbt {

// "sgt", its ablations ("sgt-seed-weights", "sgt-equal-bands", "sgt-no-gate"), whole graph
// solves ("sgt-whole-solves") and its scale filter ("sgt-scale-filter"), then the baselines'.
const std::vector<std::string>& tracker_names();

// Throws std::invalid_argument naming the known trackers for an unknown name.
std::unique_ptr<Tracker> make_tracker(const std::string& name,
                                      const baselines::BaselineOptions& options = {});

}  // namespace rgbt
