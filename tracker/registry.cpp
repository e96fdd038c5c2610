// Maps tracker names to their constructors.
#include "tracker/registry.h"

#include <algorithm>
#include <stdexcept>

#include "tracker/sgt/sgt_tracker.h"

namespace rgbt {
namespace {

// SGT and its variants: each ablation switches one learned part off, to measure what that part
// does; the last switches the scale filter on.
struct SgtVariant {
  const char* name;
  void (*configure)(sgt::SgtParams&);
};

constexpr SgtVariant sgt_variants[] = {
    {"sgt", [](sgt::SgtParams&) {}},
    {"sgt-seed-weights", [](sgt::SgtParams& p) { p.learned_patch_weights = false; }},
    {"sgt-equal-bands", [](sgt::SgtParams& p) { p.learned_modality_weights = false; }},
    {"sgt-no-gate", [](sgt::SgtParams& p) { p.confidence_gate = false; }},
    // The window centred on the last position, as the paper's search is (docs/sgt.md, Search).
    {"sgt-no-motion", [](sgt::SgtParams& p) { p.motion_prediction = 0.0; }},
    // Each graph solve whole on the frame after its learning frame (the paper's ŝ_{t-1}): better
    // patch weights, but over the rig loop's 10 ms compute budget (docs/sgt.md).
    {"sgt-whole-solves",
     [](sgt::SgtParams& p) { p.admm_iterations_per_frame = p.admm_iterations; }},
    // The paper's pyramid of sizes scored by the SVM, with the change cost, instead of the
    // discriminative scale filter (docs/sgt.md, "Scale").
    {"sgt-pyramid", [](sgt::SgtParams& p) { p.discriminative_scale = false; }},
    // The scale filter's size taken without the SVM's consent.
    {"sgt-unchecked-scale", [](sgt::SgtParams& p) { p.scale_needs_consent = false; }},
};

}  // namespace

const std::vector<std::string>& tracker_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> all;
    for (const SgtVariant& v : sgt_variants) all.emplace_back(v.name);
    const std::vector<std::string>& baselines = baselines::baseline_names();
    all.insert(all.end(), baselines.begin(), baselines.end());
    return all;
  }();
  return names;
}

void check_tracker_name(const std::string& name) {
  const std::vector<std::string>& names = tracker_names();
  if (std::find(names.begin(), names.end(), name) != names.end()) return;
  std::string known;
  for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown tracker \"" + name + "\" (known: " + known + ")");
}

std::unique_ptr<Tracker> make_tracker(const std::string& name,
                                      const baselines::BaselineOptions& options) {
  check_tracker_name(name);
  for (const SgtVariant& v : sgt_variants) {
    if (name != v.name) continue;
    sgt::SgtParams params;
    v.configure(params);
    return std::make_unique<sgt::SgtTracker>(params);
  }
  return baselines::make_baseline(name, options);
}

}  // namespace rgbt
