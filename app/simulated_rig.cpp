// The embedded simulated rig and its scenario.
#include "app/simulated_rig.h"

namespace rgbt::app {
namespace {

drivers::sim::PlantConfig plant_for(const RigConfig& config) {
  drivers::sim::PlantConfig plant;
  plant.steps_per_degree = config.turntable.steps_per_degree();
  plant.start_angle_deg = config.sim.start_angle_deg;  // wherever it was left: homing finds 0°
  plant.home_deg = config.turntable.home_angle_deg;
  return plant;
}

drivers::sim::SceneConfig scene_for(const RigConfig& config) {
  drivers::sim::SceneConfig scene = default_scene();
  scene.height = config.sim.height;
  scene.seed = config.sim.seed;
  scene.pairs_folder = config.sim.pairs_folder;
  scene.collimator.bearing_deg = config.sim.collimator_bearing_deg;
  scene.collimator.row = config.sim.collimator_row;
  return scene;
}

drivers::sim::SimCameraConfig camera_for(const RigConfig& config, drivers::sim::Band band) {
  drivers::sim::SimCameraConfig c;
  c.band = band;
  c.hfov_deg = config.sim.hfov_deg;
  c.dropout_probability = config.sim.dropout_probability;
  c.seed = config.sim.seed;
  if (band == drivers::sim::Band::thermal) {
    c.noise = 0.05;
    c.seed = config.sim.seed + 1;
    c.misalign_x_px = config.sim.misalign_x_px;
    c.misalign_y_px = config.sim.misalign_y_px;
    c.phase_s = config.sim.thermal_lag_ms / 1000.0;
  }
  return c;
}

drivers::CameraConfig frame_size(int width, int height) {
  drivers::CameraConfig c;
  c.width = width;
  c.height = height;
  c.fps = 30;
  return c;
}

}  // namespace

// Scene time starts when the rig powers on; homing takes the first second or two.
drivers::sim::SceneConfig default_scene() {
  drivers::sim::SceneConfig scene;
  scene.seed = 1;
  drivers::sim::SimTarget walker;
  walker.path = {{0.0, 0.0},    {3.0, 0.0},    {7.0, 30.0}, {9.0, 30.0},
                 {15.0, -25.0}, {17.0, -25.0}, {21.0, 0.0}};
  walker.width_deg = 4.0;
  walker.crossovers = {{10.0, 11.5}};
  scene.targets.push_back(walker);
  scene.occluders.push_back({12.0, 1.0});
  return scene;
}

SimulatedRig::SimulatedRig(rt::Clock& clock, const RigConfig& config)
    : rig_(clock, scene_for(config), plant_for(config)),
      table_(config.turntable, rig_.gpio()),
      ccd_(rig_, camera_for(config, drivers::sim::Band::visible)),
      thermal_(rig_, camera_for(config, drivers::sim::Band::thermal)) {
  ccd_.configure(frame_size(config.sim.width, config.sim.height));
  thermal_.configure(frame_size(config.sim.width, config.sim.height));
  rig_.attach(&table_);  // on the real clock for its step record only: its own thread steps it
  if (!rig_.virtual_time()) table_.start_thread(clock, config.step_rt);
}

SimulatedRig::~SimulatedRig() {
  table_.disable();
  table_.stop_thread();
}

void SimulatedRig::home() { drivers::home_and_wait(table_, rig_, 30'000'000'000); }

}  // namespace rgbt::app
