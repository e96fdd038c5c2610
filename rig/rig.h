// One rig the loop runs on, whatever it is made of: its clock, its two cameras, its turntable,
// the CCD's optics, homing, and the collimator where the rig can show one itself. The hardware,
// the simulated rig and a replay are its three kinds; the loop is set up on any of them the same
// way (rig_pipeline.h).
#pragma once

#include <functional>

#include "drivers/camera/camera.h"
#include "drivers/turntable/turntable.h"
#include "rt/clock.h"

namespace rgbt::rig {

// The collimator in front of the cameras, or taken away; only the simulated rig can do this
// itself (on hardware an operator does).
using ShowCollimator = std::function<void(bool shown)>;

class Rig {
 public:
  virtual ~Rig() = default;
  // The clock the loop keeps its deadlines on.
  virtual rt::Clock& clock() = 0;
  // Both configured, not yet streaming.
  virtual drivers::Camera& ccd() = 0;
  virtual drivers::Camera& thermal() = 0;
  virtual drivers::Turntable& table() = 0;
  // The CCD's focal length along the table's axis, in pixels: what the servo turns an offset by.
  virtual double focal_px() = 0;
  // Homes the table; throws std::runtime_error naming how long it waited when it has not homed.
  virtual void home() = 0;
  // Empty on a rig that cannot move its own collimator.
  virtual ShowCollimator collimator() { return {}; }
};

}  // namespace rgbt::rig
