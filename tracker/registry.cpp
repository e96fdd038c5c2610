// Maps tracker names to their constructors.
#include "tracker/registry.h"

#include "tracker/sgt/sgt_tracker.h"

namespace rgbt {

const std::vector<std::string>& tracker_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> all = {"sgt"};
    const std::vector<std::string>& baselines = baselines::baseline_names();
    all.insert(all.end(), baselines.begin(), baselines.end());
    return all;
  }();
  return names;
}

std::unique_ptr<Tracker> make_tracker(const std::string& name,
                                      const baselines::BaselineOptions& options) {
  if (name == "sgt") return std::make_unique<sgt::SgtTracker>();
  return baselines::make_baseline(name, options);
}

}  // namespace rgbt
