// The thermal band for a CCD frame when the thermal camera is slower than the loop: the newest
// thermal frame no older than a limit, moved by the table's turn between the two exposures, or
// none (the tracker then gives the band no weight) when it is older or its turn is not known.
#pragma once

#include <cstdint>

#include "app/capture_thread.h"
#include "calibration/turn_compensation.h"
#include "drivers/turntable/turntable.h"

namespace rgbt::app {

enum class ThermalUse {
  none,           // no thermal frame yet
  paired,         // exposed within the pairing skew of the CCD frame
  reused,         // older (or newer) than the skew, within the age limit: moved for the turn
  too_old,        // older than the age limit: the band has no weight this cycle
  uncompensated,  // the table's angle at its exposure is no longer known: no weight either
};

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

 private:
  const drivers::Turntable& table_;
  double focal_px_;
  calibration::PanCompensation pan_;
  std::int64_t skew_ns_;
  std::int64_t max_age_ns_;
  CapturedFrame moved_;
};

}  // namespace rgbt::app
