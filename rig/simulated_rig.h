// The simulated rig (`rig: sim`, the default): the embedded scenario (a target walking across
// the scene, behind a pole, through a thermal crossover), the stepper plant, the real turntable
// driver on the fake GPIO, and the two simulated cameras, set up from the configuration.
#pragma once

#include "drivers/sim/sim_camera.h"
#include "rig/rig_settings.h"

namespace rgbt::rig {

drivers::sim::SceneConfig default_scene();

// The simulated thermal camera's frame: sim.thermal_width × sim.thermal_height, or the CCD's.
int simulated_thermal_width(const SimSettings& sim);
int simulated_thermal_height(const SimSettings& sim);
// How the simulated thermal camera's pixels lie on the CCD's without its lens offset: the
// identity for the CCD's twin, else the two lenses' scale about the frames' centres.
calibration::AlignmentModel simulated_lens_alignment(const SimSettings& sim);

class SimulatedRig {
 public:
  // On a virtual clock the rig runs the turntable's step events; on the real clock the
  // turntable steps on its own thread.
  SimulatedRig(rt::Clock& clock, const RigSettings& config);
  ~SimulatedRig();

  // Homes the table; throws std::runtime_error if it has not homed within 30 s.
  void home();

  drivers::sim::SimRig& rig() { return rig_; }
  drivers::Turntable& table() { return table_; }
  drivers::sim::SimCamera& ccd() { return ccd_; }
  drivers::sim::SimCamera& thermal() { return thermal_; }

 private:
  drivers::sim::SimRig rig_;
  drivers::Turntable table_;
  drivers::sim::SimCamera ccd_;
  drivers::sim::SimCamera thermal_;
};

}  // namespace rgbt::rig
