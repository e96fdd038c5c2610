// The OpenCV 4.6 baselines of the benchmark: KCF and CSRT per modality and their RGB-T fusions.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "tracker/tracker.h"

namespace rgbt::baselines {

struct BaselineOptions {
  // KCF stops moving once its response peak falls under this (OpenCV's detect_thresh).
  float kcf_detect_threshold = 0.5f;
};

// kcf, csrt (visible); kcf-t, csrt-t (thermal); kcf-rgbt, csrt-rgbt (one tracker per modality,
// boxes averaged, as the RGBT234 paper builds CSR-DCF+RGBT); csrt-fused (one CSRT whose
// features span both modalities).
const std::vector<std::string>& baseline_names();

// Throws std::invalid_argument naming the known trackers for an unknown name.
std::unique_ptr<Tracker> make_baseline(const std::string& name,
                                       const BaselineOptions& options = {});

}  // namespace rgbt::baselines
