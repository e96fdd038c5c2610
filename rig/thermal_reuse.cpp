// Choosing, ageing and moving the thermal frame a CCD frame is tracked with.
#include "rig/thermal_reuse.h"

#include <cstdlib>

namespace rgbt::rig {

ThermalReuse::ThermalReuse(const drivers::Turntable& table, double focal_px, std::int64_t skew_ns,
                           std::int64_t max_age_ns, const CaptureThread& thermal)
    : table_(table),
      focal_px_(focal_px),
      pan_(thermal.frame_size().width, focal_px),
      skew_ns_(skew_ns),
      max_age_ns_(max_age_ns) {
  moved_.image.create(thermal.frame_size(), CV_8UC1);
}

ThermalChoice ThermalReuse::choose(const CapturedFrame& ccd, const CapturedFrame* thermal) {
  ThermalChoice choice;
  if (thermal == nullptr) return choice;
  choice.age_ns = ccd.timestamp_ns - thermal->timestamp_ns;
  // A frame exposed after the CCD's (the thermal camera's phase) is as far from it the other way.
  if (std::llabs(choice.age_ns) > max_age_ns_) {
    choice.use = ThermalUse::too_old;
    return choice;
  }
  if (!table_.angle_known_at(thermal->timestamp_ns) || !table_.angle_known_at(ccd.timestamp_ns)) {
    choice.use = ThermalUse::uncompensated;
    return choice;
  }
  // The table's angle between the exposures, less the target's own turn: where the target lies
  // relative to the table is what the frame is moved for.
  const double exposed_deg = table_.angle_at(thermal->timestamp_ns);
  const double now_deg = table_.angle_at(ccd.timestamp_ns) -
                         target_rate_deg_s() * static_cast<double>(choice.age_ns) / 1e9;
  choice.shift_px = calibration::turn_shift_px(focal_px_, exposed_deg, now_deg);
  pan_.turn(exposed_deg, now_deg);
  pan_.move(thermal->image, moved_.image);
  moved_.timestamp_ns = thermal->timestamp_ns;
  moved_.sequence = thermal->sequence;
  moved_.flags = thermal->flags;
  moved_.truth = thermal->truth;
  choice.use = std::llabs(choice.age_ns) <= skew_ns_ ? ThermalUse::paired : ThermalUse::reused;
  choice.frame = &moved_;
  return choice;
}

void ThermalReuse::saw_target(std::int64_t exposure_ns, double bearing_deg) {
  bearings_[seen_ % bearings_.size()] = {exposure_ns, bearing_deg};
  ++seen_;
}

double ThermalReuse::target_rate_deg_s() const {
  if (seen_ < 2) return 0.0;
  const std::size_t n = bearings_.size();
  const Bearing& newest = bearings_[(seen_ - 1) % n];
  const Bearing& oldest = bearings_[seen_ > n ? seen_ % n : 0];
  const auto seconds = static_cast<double>(newest.exposure_ns - oldest.exposure_ns) / 1e9;
  return seconds > 0.0 ? (newest.deg - oldest.deg) / seconds : 0.0;
}

}  // namespace rgbt::rig
