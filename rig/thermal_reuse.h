// The thermal band for a CCD frame when the thermal camera is slower than the loop: the newest
// thermal frame no older than a limit, moved by the table's turn between the two exposures less
// the target's own turn, or none (the tracker then gives the band no weight) when it is older or
// the table's turn is not known.
#pragma once

#include <array>
#include <cstdint>

#include "calibration/turn_compensation.h"
#include "drivers/turntable/turntable.h"
#include "rig/capture_thread.h"
#include "rig/cycle_topic.h"

namespace rgbt::rig {

struct ThermalChoice {
  const CapturedFrame* frame = nullptr;  // the frame to track with; null: none this cycle
  ThermalUse use = ThermalUse::none;
  std::int64_t age_ns = 0;  // CCD exposure minus thermal exposure
  double shift_px = 0.0;    // how far its centre was moved right for the table's turn
};

class ThermalReuse {
 public:
  // `focal_px`: the CCD's lens, whose grid the thermal frames are registered onto; `thermal`'s
  // frame size sizes the moved frame. Only the 8-bit image the tracker reads is moved: the
  // recorder keeps the frame as the camera gave it.
  ThermalReuse(const drivers::Turntable& table, double focal_px, std::int64_t skew_ns,
               std::int64_t max_age_ns, const CaptureThread& thermal);

  // The thermal band for the CCD frame `ccd` from `thermal` (null when there is none). The
  // returned frame lives until the next call. The same work every cycle with a frame: each of its
  // pixels is moved once, whatever the shift.
  ThermalChoice choose(const CapturedFrame& ccd, const CapturedFrame* thermal);

  // The target's bearing (the table's angle plus its angle off the axis) in a frame exposed at
  // `exposure_ns`, as the tracker found it. A target the table follows turns with it: moved for
  // the table's turn alone, an older frame would put the target that far from where it is.
  void saw_target(std::int64_t exposure_ns, double bearing_deg);
  void lost_target() { seen_ = 0; }  // a new target, or none
  // The target's turn rate over the last bearings seen, 0 before two.
  double target_rate_deg_s() const;

 private:
  const drivers::Turntable& table_;
  double focal_px_;
  calibration::PanCompensation pan_;
  std::int64_t skew_ns_;
  std::int64_t max_age_ns_;
  CapturedFrame moved_;
  struct Bearing {
    std::int64_t exposure_ns = 0;
    double deg = 0.0;
  };
  // 10 frames, a third of a second at 30 Hz: a box's jitter of a pixel on a 40° CCD of 320
  // columns reads as 0.4°/s over it, a tenth of a pixel over a 115 ms old thermal frame.
  std::array<Bearing, 10> bearings_{};
  std::size_t seen_ = 0;  // bearings recorded since the last lost_target()
};

}  // namespace rgbt::rig
