// The rig's settings as plain structs: which rig (the simulated one, or hardware), the loop, the
// cameras, the GPIO lines, the turntable's mechanics, the servo, the simulation and the
// calibration. The rig's pipeline takes them from whoever read them (the configuration file, a
// recorded session), and knows no file format.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "calibration/alignment_check.h"
#include "calibration/collimator_target.h"
#include "drivers/camera/camera.h"
#include "drivers/camera/frame_conversion.h"
#include "drivers/gpio/gpio_lines.h"
#include "drivers/turntable/turntable.h"
#include "drivers/turntable/visual_servo.h"
#include "rig/target_wait.h"
#include "rt/rt_setup.h"
#include "tracker/box.h"

namespace rgbt::rig {

struct RigLoopConfig {
  std::int64_t period_ns = 33'333'333;
  std::int64_t skew_ns = 20'000'000;  // a CCD and a thermal frame further apart are not a pair:
                                      // the thermal frame is one reused from earlier
  // A thermal frame exposed longer than this before (or after) the CCD frame is not used: the
  // band has no weight that cycle. 60 ms: with a Lepton's 8.7 Hz beside a 30 Hz CCD, older
  // frames cost the simulated rig its target at the thermal crossover (docs/rig.md). Only for a
  // thermal camera slower than the loop; for one as fast, the limit is the skew.
  std::int64_t thermal_max_age_ns = 60'000'000;
  std::int64_t phase_ns = 15'000'000;  // the first deadline after start: mid-frame, when the
                                       // cameras started together just before, so both frames
                                       // of a pair have arrived when the loop wakes
  std::uint64_t degrade_after = 3;     // consecutive overruns before tracking every other cycle
  std::uint64_t stop_after = 10;       // … before the turntable is stopped
  std::int64_t camera_stall_ns = 1'000'000'000;  // no frame this long: the turntable is stopped
  TargetWaitConfig wait;                         // the table while the target is uncertain or lost
};

// What happens in the simulated world: the target walks across, behind a pole and through a
// thermal crossover (walk), or it also goes behind a wall, leaves the field of view and comes
// back elsewhere (leaves: the scene the table's wait for a lost target is tested on).
enum class SimScenario { walk, leaves };

struct SimSettings {
  SimScenario scenario = SimScenario::walk;
  int width = 640;
  int height = 480;
  std::uint64_t seed = 1;
  std::string pairs_folder;  // build the scene from aligned pairs instead of procedurally
  double start_angle_deg = 7.0;
  double hfov_deg = 40.0;
  // The thermal camera, when it is not the CCD's twin: its frame (0: the CCD's), its rate and its
  // lens (0: the CCD's field of view); misalign_* is its lens offset, in its own pixels.
  int thermal_width = 0;
  int thermal_height = 0;
  double thermal_fps = 30.0;
  double thermal_hfov_deg = 0.0;
  double misalign_x_px = 0.0;
  double misalign_y_px = 0.0;
  double dropout_probability = 0.0;
  double thermal_lag_ms = 0.0;          // the thermal camera exposes this long after the CCD
  double collimator_bearing_deg = 0.0;  // where `calibrate` finds the simulated collimator
  double collimator_row = 0.45;
};

// How the rig is calibrated, checked at start-up and watched for drift (docs/calibration.md).
struct CalibrationSettings {
  std::string file;  // the stored calibration; empty: none
  calibration::CalibrationPolicy policy;
  std::string model = "auto";  // auto: a translation from fewer than 3 positions, else a similarity
  int frames = 10;             // frames averaged per target position
  std::vector<double> sweep_deg;  // turntable angles to measure the target at; empty: where it is
  double settle_s = 0.5;          // wait after each move before measuring
  calibration::TargetSpec target;
  int drift_every = 150;             // cycles between drift estimates in the loop (5 s); 0: never
  double drift_smoothing = 0.2;      // weight of each new estimate
  int drift_search_px = 8;           // the largest residual looked for
  int drift_decimation = 1;          // 2: at half the size, cheaper but biased by what differs
  double drift_max_motion_px = 0.1;  // scene motion between the two exposures an estimate bears
};

struct RigSettings {
  bool simulated = true;  // `rig: sim` (the default) or `rig: hardware`
  RigLoopConfig loop;
  rt::RtRequest rt;          // the loop thread
  rt::RtRequest capture_rt;  // the two capture threads
  rt::RtRequest step_rt;     // the turntable's step thread
  std::string tracker = "sgt";
  Box start_box;  // hardware: where to start tracking (x, y, w, h); zero: idle until a target
  drivers::CameraConfig visible;
  drivers::CameraConfig infrared;
  drivers::ThermalMapping thermal_mapping;
  // A radiometric camera's counts per kelvin (TLinear: 100, or 10 at low resolution; 0: raw
  // counts), which lets a fixed mapping be given in degrees Celsius: low_c and high_c become
  // thermal_mapping's low and high as the file is read (NaN: not given).
  int counts_per_kelvin = 0;
  double mapping_low_c = std::numeric_limits<double>::quiet_NaN();
  double mapping_high_c = std::numeric_limits<double>::quiet_NaN();
  double hfov_deg = 40.0;
  drivers::GpioConfig gpio;
  bool gpio_fake = false;  // `gpio.backend: fake`: fake lines and the simulated stepper
  drivers::TurntableMechanics turntable;
  drivers::ServoConfig servo;
  SimSettings sim;
  CalibrationSettings calibration;
  std::string text;  // the file as read, kept with a capture session
};

}  // namespace rgbt::rig
