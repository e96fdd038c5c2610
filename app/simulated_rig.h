// The simulated rig (`rig: sim`, the default): the embedded scenario (a target walking across
// the scene, behind a pole, through a thermal crossover), the stepper plant, the real turntable
// driver on the fake GPIO, and the two simulated cameras, set up from the configuration.
#pragma once

#include "app/rig_config.h"
#include "drivers/sim/sim_camera.h"

namespace rgbt::app {

drivers::sim::SceneConfig default_scene();

class SimulatedRig {
 public:
  // On a virtual clock the rig runs the turntable's step events; on the real clock the
  // turntable steps on its own thread.
  SimulatedRig(rt::Clock& clock, const RigConfig& config);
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

}  // namespace rgbt::app
