// What the turntable does while the tracker is unsure of the target or has lost it: it holds
// still, or sweeps a span around the bearing where the target was last tracked, inside the soft
// limits, so that the target can come back into view. It never chases a box it does not trust.
#pragma once

#include "drivers/turntable/turntable.h"

namespace rgbt::rig {

enum class OnLost { hold, sweep };

struct TargetWaitConfig {
  OnLost on_lost = OnLost::hold;
  double sweep_rate_deg_s = 10.0;
  double sweep_span_deg = 30.0;  // the whole span, centred on the last bearing
};

class TargetWait {
 public:
  // `period_s`: how often rate() is asked, the loop's period.
  TargetWait(const TargetWaitConfig& config, const drivers::TurntableMechanics& mechanics,
             double period_s)
      : config_(config), mechanics_(mechanics), period_s_(period_s) {}

  // A tracked frame: where the target was, for a sweep to centre on, and which way it was going,
  // for the sweep to start that way (further along its path is where a target that went behind
  // something or out of view most often is).
  void saw_target(double bearing_deg);
  // The rate to command on a cycle without a trusted box, with the table at `angle_deg`.
  double rate(double angle_deg);
  // The ends of the sweep: the span round the last bearing, moved inside the soft limits.
  double low_deg() const;
  double high_deg() const;

 private:
  TargetWaitConfig config_;
  drivers::TurntableMechanics mechanics_;
  double period_s_;
  double bearing_deg_ = 0.0;
  double direction_ = 1.0;
};

}  // namespace rgbt::rig
