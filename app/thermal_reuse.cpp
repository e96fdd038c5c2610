// Choosing, ageing and moving the thermal frame a CCD frame is tracked with.
#include "app/thermal_reuse.h"

#include <cstdlib>

namespace rgbt::app {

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
  const double exposed_deg = table_.angle_at(thermal->timestamp_ns);
  const double now_deg = table_.angle_at(ccd.timestamp_ns);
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

}  // namespace rgbt::app
