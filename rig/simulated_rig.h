// The simulated rig (`rig: sim`, the default): the embedded scenarios (a target walking across
// the scene, behind a pole, through a thermal crossover; and one that also loses it), the stepper
// plant, the real turntable
// driver on the fake GPIO, and the two simulated cameras, set up from the configuration.
#pragma once

#include "drivers/sim/sim_camera.h"
#include "rig/rig.h"
#include "rig/rig_settings.h"

namespace rgbt::rig {

// The scenario's world; its times start when the rig powers on.
drivers::sim::SceneConfig scene_of(SimScenario scenario);

// The simulated thermal camera's frame: sim.thermal_width × sim.thermal_height, or the CCD's.
int simulated_thermal_width(const SimSettings& sim);
int simulated_thermal_height(const SimSettings& sim);
// How the simulated thermal camera's pixels lie on the CCD's without its lens offset: the
// identity for the CCD's twin, else the two lenses' scale about the frames' centres.
calibration::AlignmentModel simulated_lens_alignment(const SimSettings& sim);

class SimulatedRig final : public Rig {
 public:
  // On a virtual clock the rig runs the turntable's step events; on the real clock the
  // turntable steps on its own thread.
  SimulatedRig(rt::Clock& clock, const RigSettings& config);
  ~SimulatedRig() override;

  // The simulator's clock: on a virtual clock it runs the turntable's step events.
  rt::Clock& clock() override { return simulator_; }
  drivers::sim::SimCamera& ccd() override { return ccd_; }
  drivers::sim::SimCamera& thermal() override { return thermal_; }
  drivers::Turntable& table() override { return table_; }
  double focal_px() override { return ccd_.focal_px(); }
  // Within 30 s.
  void home() override;
  ShowCollimator collimator() override {
    return [this](bool shown) { simulator_.show_collimator(shown); };
  }

  drivers::sim::Simulator& simulator() { return simulator_; }

 private:
  drivers::sim::Simulator simulator_;
  drivers::Turntable table_;
  drivers::sim::SimCamera ccd_;
  drivers::sim::SimCamera thermal_;
};

}  // namespace rgbt::rig
