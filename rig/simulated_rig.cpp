// The embedded simulated rig and its scenario.
#include "rig/simulated_rig.h"

#include <algorithm>
#include <cmath>

namespace rgbt::rig {
namespace {

drivers::sim::PlantConfig plant_for(const RigSettings& config) {
  drivers::sim::PlantConfig plant;
  plant.steps_per_degree = config.turntable.steps_per_degree();
  plant.start_angle_deg = config.sim.start_angle_deg;  // wherever it was left: homing finds 0°
  plant.home_deg = config.turntable.home_angle_deg;
  return plant;
}

drivers::sim::SceneConfig scene_for(const RigSettings& config) {
  drivers::sim::SceneConfig scene = scene_of(config.sim.scenario);
  scene.height = config.sim.height;
  scene.seed = config.sim.seed;
  scene.pairs_folder = config.sim.pairs_folder;
  scene.collimator.bearing_deg = config.sim.collimator_bearing_deg;
  scene.collimator.row = config.sim.collimator_row;
  return scene;
}

double thermal_hfov_deg(const SimSettings& sim) {
  return sim.thermal_hfov_deg > 0.0 ? sim.thermal_hfov_deg : sim.hfov_deg;
}

drivers::sim::SimCameraConfig camera_for(const RigSettings& config, drivers::sim::Band band) {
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
    c.hfov_deg = thermal_hfov_deg(config.sim);
    c.height = simulated_thermal_height(config.sim);
    c.fps = config.sim.thermal_fps;
    c.scene_focal_px = drivers::focal_length_px(config.sim.width, config.sim.hfov_deg);
  }
  return c;
}

drivers::CameraConfig frame_size(int width, int height, double fps) {
  drivers::CameraConfig c;
  c.width = width;
  c.height = height;
  c.fps = std::max(1, static_cast<int>(std::lround(fps)));  // the sim camera keeps the exact rate
  return c;
}

}  // namespace

int simulated_thermal_width(const SimSettings& sim) {
  return sim.thermal_width > 0 ? sim.thermal_width : sim.width;
}

int simulated_thermal_height(const SimSettings& sim) {
  return sim.thermal_height > 0 ? sim.thermal_height : sim.height;
}

calibration::AlignmentModel simulated_lens_alignment(const SimSettings& sim) {
  return calibration::lens_alignment(
      sim.width, sim.height, drivers::focal_length_px(sim.width, sim.hfov_deg),
      simulated_thermal_width(sim), simulated_thermal_height(sim),
      drivers::focal_length_px(simulated_thermal_width(sim), thermal_hfov_deg(sim)));
}

// Scene time starts when the rig powers on; homing takes the first second or two.
drivers::sim::SceneConfig scene_of(SimScenario scenario) {
  drivers::sim::SceneConfig scene;
  scene.seed = 1;
  drivers::sim::SimTarget walker;
  walker.width_deg = 4.0;
  if (scenario == SimScenario::walk) {
    walker.path = {{0.0, 0.0},    {3.0, 0.0},    {7.0, 30.0}, {9.0, 30.0},
                   {15.0, -25.0}, {17.0, -25.0}, {21.0, 0.0}};
    walker.crossovers = {{10.0, 11.5}};
    scene.occluders.push_back({12.0, 1.0});
  } else {
    // Behind a wall 8° wide at 6° a second (hidden whole for 2/3 s, about 20 cycles), then out of
    // the field of view at once for 3 s (round a corner), back 3° from where it went.
    walker.path = {{0.0, 0.0},    {3.0, 0.0},   {5.0, 12.0},   {7.0, 24.0},  {10.0, 24.0},
                   {10.05, 80.0}, {13.0, 80.0}, {13.05, 27.0}, {16.0, 27.0}, {19.0, 10.0}};
    scene.occluders.push_back({18.0, 8.0});
  }
  scene.targets.push_back(walker);
  return scene;
}

SimulatedRig::SimulatedRig(rt::Clock& clock, const RigSettings& config)
    : simulator_(clock, scene_for(config), plant_for(config)),
      table_(config.turntable, simulator_.gpio()),
      ccd_(simulator_, camera_for(config, drivers::sim::Band::visible)),
      thermal_(simulator_, camera_for(config, drivers::sim::Band::thermal)) {
  ccd_.configure(frame_size(config.sim.width, config.sim.height, 30.0));
  thermal_.configure(frame_size(simulated_thermal_width(config.sim),
                                simulated_thermal_height(config.sim), config.sim.thermal_fps));
  simulator_.attach(
      &table_);  // on the real clock for its step record only: its own thread steps it
  if (!simulator_.virtual_time()) table_.start_thread(clock, config.step_rt);
}

SimulatedRig::~SimulatedRig() {
  table_.disable();
  table_.stop_thread();
}

void SimulatedRig::home() { drivers::home_and_wait(table_, simulator_, 30'000'000'000); }

}  // namespace rgbt::rig
