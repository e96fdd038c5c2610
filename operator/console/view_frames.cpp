// The live view's triple buffer between the loop and the console's encoder.
#include "operator/console/view_frames.h"

namespace rgbt::op {

using rig::CapturedFrame;
using rig::CycleRecord;

ViewFrames::ViewFrames(int width, int height, std::int64_t min_interval_ns)
    : min_interval_ns_(min_interval_ns) {
  for (ViewFrame& slot : slots_) {
    slot.visible = cv::Mat::zeros(height, width, CV_8UC3);
    slot.infrared = cv::Mat::zeros(height, width, CV_8UC1);
  }
}

void ViewFrames::on_cycle(const rig::CycleSample& sample) {
  if (sample.visible == nullptr || !watching_.load(std::memory_order_acquire)) return;
  const CapturedFrame& visible = *sample.visible;
  const CapturedFrame* infrared = sample.infrared;
  const CycleRecord& record = sample.record;
  if (copied_ && record.deadline_ns - last_copy_ns_ < min_interval_ns_) return;
  ViewFrame& slot = slots_[static_cast<std::size_t>(writing_)];
  // Same size and type as the slot's: copyTo writes in place and allocates nothing. A frame of
  // another size (none is expected) is not shown rather than reallocated on the loop's thread.
  if (visible.image.size() != slot.visible.size() || visible.image.type() != CV_8UC3) return;
  visible.image.copyTo(slot.visible);
  if (infrared != nullptr && infrared->image.size() == slot.infrared.size() &&
      infrared->image.type() == CV_8UC1)
    infrared->image.copyTo(slot.infrared);
  slot.record = record;
  last_copy_ns_ = record.deadline_ns;
  copied_ = true;
  writing_ = ready_.exchange(writing_ | fresh_bit, std::memory_order_acq_rel) & ~fresh_bit;
}

const ViewFrame* ViewFrames::take() {
  if ((ready_.load(std::memory_order_acquire) & fresh_bit) == 0) return nullptr;
  reading_ = ready_.exchange(reading_, std::memory_order_acq_rel) & ~fresh_bit;
  return &slots_[static_cast<std::size_t>(reading_)];
}

}  // namespace rgbt::op
