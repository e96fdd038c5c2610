// The replay's rig: the simulated stepper with no scene, homed, then the two recorded bands.
#include "rig/replay_rig.h"

#include "drivers/camera/camera.h"
#include "drivers/gpio/fake_gpio.h"

namespace rgbt::rig {
namespace {

// A replay's frames are recorded: the simulator renders nothing, so its scene is the smallest.
drivers::sim::SceneConfig no_scene() {
  drivers::sim::SceneConfig scene;
  scene.height = 16;
  scene.pixels_per_degree = 1.0;
  return scene;
}

drivers::sim::PlantConfig plant_for(const drivers::TurntableMechanics& mechanics) {
  drivers::sim::PlantConfig plant;
  plant.steps_per_degree = mechanics.steps_per_degree();
  return plant;
}

rt::Clock& base_clock(std::optional<rt::VirtualClock>& virtual_clock, bool virtual_time) {
  if (!virtual_time) return rt::monotonic_clock();
  return virtual_clock.emplace(1'000'000'000);
}

drivers::FileCameraOptions paced(const ReplaySource& source) {
  drivers::FileCameraOptions options;
  options.fps = source.fps;
  options.first_frames = source.frames;
  return options;
}

}  // namespace

ReplayRig::ReplayRig(const ReplaySource& source, const drivers::TurntableMechanics& mechanics,
                     double hfov_deg)
    : sim_(base_clock(virtual_clock_, source.virtual_time), no_scene(), plant_for(mechanics)),
      table_(mechanics, sim_.gpio()),
      ccd_(paced(source), sim_),
      thermal_(paced(source), sim_),
      hfov_deg_(hfov_deg) {
  sim_.attach(&table_);
  if (!source.virtual_time) table_.start_thread(sim_.clock());
  drivers::home_and_wait(table_, sim_, 30'000'000'000);
  drivers::CameraConfig band;
  band.device = (source.folder / "visible").string();
  ccd_.configure(band);
  band.device = (source.folder / "infrared").string();
  thermal_.configure(band);
}

ReplayRig::~ReplayRig() {
  table_.disable();
  table_.stop_thread();
}

std::size_t ReplayRig::write_gpio_trace(const std::filesystem::path& file) {
  drivers::write_gpio_edges(file, sim_.gpio().edges());
  return sim_.gpio().edges_not_kept();
}

double ReplayRig::focal_px() { return drivers::focal_length_px(ccd_.granted().width, hfov_deg_); }

}  // namespace rgbt::rig
