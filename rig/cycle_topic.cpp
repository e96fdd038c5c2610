// The loop's topic: its subscribers in fixed storage, and the patch weights' summary it carries.
#include "rig/cycle_topic.h"

#include <algorithm>
#include <stdexcept>

namespace rgbt::rig {

PatchWeightSummary summarise(const PatchWeights& weights) {
  PatchWeightSummary summary;
  const float largest = *std::max_element(weights.begin(), weights.end());
  for (const float w : weights) {
    summary.mean += w / static_cast<double>(weights.size());
    summary.suppressed += w < 0.75f * largest ? 1 : 0;
  }
  return summary;
}

void CycleTopic::subscribe(CycleSubscriber& subscriber) {
  if (count_ == capacity)
    throw std::logic_error("the loop's topic holds " + std::to_string(capacity) + " subscribers");
  subscribers_[count_++] = &subscriber;
}

void CycleTopic::unsubscribe(CycleSubscriber& subscriber) {
  const auto last = subscribers_.begin() + static_cast<std::ptrdiff_t>(count_);
  const auto kept = std::remove(subscribers_.begin(), last, &subscriber);
  std::fill(kept, last, nullptr);
  count_ = static_cast<std::size_t>(kept - subscribers_.begin());
}

void CycleTopic::publish(const CycleSample& sample) const {
  for (std::size_t k = 0; k < count_; ++k) subscribers_[k]->on_cycle(sample);
}

}  // namespace rgbt::rig
