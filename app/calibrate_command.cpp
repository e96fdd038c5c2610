// `rgbt-rig calibrate` (the collimator measured live on the rig, or offline from target images)
// and `rgbt-rig align` (the drift estimator on one pair).
#include <cstdio>
#include <iostream>
#include <opencv2/imgcodecs.hpp>

#include "app/commands.h"
#include "app/rig_config.h"
#include "base/atomic_file.h"
#include "base/image_folder.h"
#include "base/image_header.h"
#include "base/json.h"
#include "calibration/alignment_estimator.h"
#include "calibration/calibration_file.h"
#include "calibration/collimator_target.h"
#include "rig/hardware_rig.h"
#include "rig/rig_alignment.h"
#include "rig/simulated_rig.h"

namespace rgbt::app {

using calibration::calibration_json;
using calibration::save_calibration;
using rig::calibrate_rig;
using rig::CalibrationSettings;
using rig::fit_calibration;
using rig::HardwareRig;
using rig::point_from;
using rig::Rig;
using rig::ShowCollimator;
using rig::SimulatedRig;

namespace {

namespace fs = std::filesystem;

struct CalibrateOptions {
  std::string config_file;
  std::string out;
  std::string json;
  std::string visible_dir;
  std::string infrared_dir;
  std::string visible_camera = "unknown";  // offline: the cameras the images came from
  std::string infrared_camera = "unknown";
  std::vector<double> sweep_deg;
  int frames = 0;
  std::string model;
  bool virtual_clock = false;
  double group_px = 2.0;
};

std::string size_text(const cv::Mat& image) {
  return std::to_string(image.cols) + "x" + std::to_string(image.rows);
}

cv::Mat read_image(const fs::path& file) {
  base::refuse_oversized_image(file);
  cv::Mat image = cv::imread(file.string(), cv::IMREAD_ANYDEPTH | cv::IMREAD_ANYCOLOR);
  if (image.empty()) throw std::runtime_error(file.string() + ": cannot decode the image");
  return image;
}

calibration::TargetDetection detect_in(const fs::path& file, const cv::Mat& image,
                                       const CalibrationSettings& settings) {
  const calibration::DetectionResult r = calibration::detect_target(image, settings.target);
  if (!r.found) throw std::runtime_error(file.string() + ": " + r.reason);
  return r.target;
}

// Consecutive pairs whose CCD target lies within `group_px` of the run's first are frames of one
// target position (a sequence held at one angle); each run is averaged into one point.
calibration::Calibration calibrate_offline(const CalibrateOptions& o,
                                           const CalibrationSettings& settings) {
  const std::vector<fs::path> visible = base::image_files_in(o.visible_dir);
  const std::vector<fs::path> infrared = base::image_files_in(o.infrared_dir);
  if (visible.empty()) throw std::runtime_error(o.visible_dir + ": no images");
  if (visible.size() != infrared.size())
    throw std::runtime_error(o.visible_dir + " holds " + std::to_string(visible.size()) +
                             " images but " + o.infrared_dir + " " +
                             std::to_string(infrared.size()) + ": one target image per band each");
  std::vector<calibration::CalibrationPoint> points;
  std::vector<calibration::TargetDetection> run_v;
  std::vector<calibration::TargetDetection> run_ir;
  const auto close_run = [&] {
    if (run_v.empty()) return;
    points.push_back(point_from(calibration::average_detections(run_v),
                                calibration::average_detections(run_ir)));
    run_v.clear();
    run_ir.clear();
  };
  cv::Size size;
  cv::Size thermal_size;
  for (std::size_t i = 0; i < visible.size(); ++i) {
    const cv::Mat v = read_image(visible[i]);
    const cv::Mat ir = read_image(infrared[i]);
    // Each band keeps its own size (a 160x120 core beside a 640x480 CCD); the map is for those.
    if (i > 0 && v.size() != size)
      throw std::runtime_error(visible[i].string() + " is " + size_text(v) +
                               ", another size than the images before it (" +
                               std::to_string(size.width) + "x" + std::to_string(size.height) +
                               ")");
    if (i > 0 && ir.size() != thermal_size)
      throw std::runtime_error(infrared[i].string() + " is " + size_text(ir) +
                               ", another size than the images before it (" +
                               std::to_string(thermal_size.width) + "x" +
                               std::to_string(thermal_size.height) + ")");
    size = v.size();
    thermal_size = ir.size();
    const calibration::TargetDetection dv = detect_in(visible[i], v, settings);
    const calibration::TargetDetection dir = detect_in(infrared[i], ir, settings);
    if (!run_v.empty() && std::hypot(dv.x - run_v.front().x, dv.y - run_v.front().y) > o.group_px)
      close_run();
    run_v.push_back(dv);
    run_ir.push_back(dir);
  }
  close_run();
  return fit_calibration(std::move(points), settings, o.visible_camera, o.infrared_camera,
                         {size.width, size.height, thermal_size.width, thermal_size.height});
}

// Homes the rig, puts the collimator before the cameras where the rig can itself (on hardware
// an operator has), and measures.
calibration::Calibration calibrate_on(Rig& rig, const rig::CalibrationSettings& settings) {
  rig.home();
  if (const ShowCollimator show = rig.collimator()) show(true);
  rig.ccd().start();
  rig.thermal().start();
  return calibrate_rig(rig.ccd(), rig.thermal(), rig.table(), rig.clock(), settings);
}

calibration::Calibration calibrate_live(const RigConfig& config, bool virtual_clock) {
  if (config.simulated) {
    rt::VirtualClock virtual_time(1'000'000'000);
    rt::Clock& clock =
        virtual_clock ? static_cast<rt::Clock&>(virtual_time) : rt::monotonic_clock();
    SimulatedRig sim(clock, config);
    return calibrate_on(sim, config.calibration);
  }
  if (virtual_clock)
    throw std::invalid_argument("--virtual-clock calibrates the simulated rig only");
  HardwareRig hardware(config);
  return calibrate_on(hardware, config.calibration);
}

void print_calibration(const calibration::Calibration& c, const std::string& out) {
  std::printf("%s: %s from %zu target position(s), dx %+.3f px, dy %+.3f px, RMS %.3f px\n",
              out.c_str(), std::string(calibration::to_string(c.model.kind)).c_str(),
              c.points.size(), c.model.dx(), c.model.dy(), c.rms_px);
  for (const calibration::CalibrationPoint& p : c.points)
    std::printf(
        "  infrared (%.2f, %.2f) -> visible (%.2f, %.2f): residual %.3f px, %d frames, "
        "spread %.3f px\n",
        p.pair.infrared.x(), p.pair.infrared.y(), p.pair.visible.x(), p.pair.visible.y(),
        p.residual_px, p.frames, p.spread_px);
}

void calibrate(const CalibrateOptions& o) {
  RigConfig config = o.config_file.empty() ? default_rig_config() : load_rig_config(o.config_file);
  if (!o.sweep_deg.empty()) config.calibration.sweep_deg = o.sweep_deg;
  if (o.frames > 0) config.calibration.frames = o.frames;
  if (!o.model.empty()) config.calibration.model = o.model;
  if (o.visible_dir.empty() != o.infrared_dir.empty())
    throw std::invalid_argument("--visible and --infrared go together");
  const calibration::Calibration c = o.visible_dir.empty()
                                         ? calibrate_live(config, o.virtual_clock)
                                         : calibrate_offline(o, config.calibration);
  save_calibration(o.out, c);
  if (!o.json.empty()) base::write_file_atomically(o.json, calibration_json(c));
  print_calibration(c, o.out);
}

struct AlignOptions {
  std::string visible;
  std::string infrared;
  std::string json;
  int search_px = 12;
  int decimation = 1;
};

void align(const AlignOptions& o) {
  const cv::Mat visible = read_image(o.visible);
  const cv::Mat infrared = read_image(o.infrared);
  if (visible.size() != infrared.size())
    throw std::runtime_error(o.visible + " is " + size_text(visible) + " but " + o.infrared +
                             " is " + size_text(infrared) + ": align compares pairs of one size");
  cv::Mat thermal = infrared;
  if (infrared.channels() == 3) cv::extractChannel(infrared, thermal, 0);
  calibration::AlignmentEstimatorConfig config;
  config.width = visible.cols;
  config.height = visible.rows;
  config.search_px = o.search_px;
  config.decimation = o.decimation;
  calibration::AlignmentEstimator estimator(config);
  const calibration::AlignmentShift shift = estimator.estimate(visible, thermal);
  if (!shift.valid)
    throw std::runtime_error(o.visible + " and " + o.infrared + ": no estimate: " + shift.reason);
  std::printf("dx %+.3f px, dy %+.3f px (maps infrared onto visible), confidence %.2f\n", shift.dx,
              shift.dy, shift.confidence);
  if (!o.json.empty())
    base::write_file_atomically(
        o.json, "{\"dx\":" + base::json_number(shift.dx) +
                    ",\"dy\":" + base::json_number(shift.dy) +
                    ",\"confidence\":" + base::json_number(shift.confidence) + "}\n");
}

}  // namespace

void add_calibration_commands(CLI::App& app) {
  auto o = std::make_shared<CalibrateOptions>();
  CLI::App* c = app.add_subcommand("calibrate",
                                   "Measure the thermal camera's alignment to the CCD with the "
                                   "collimator (docs/calibration.md)");
  c->add_option("--config", o->config_file, "Rig configuration; none: the simulated rig");
  c->add_option("--out", o->out, "The calibration to write (YAML)")->required();
  c->add_option("--json", o->json, "Also write the result as JSON");
  c->add_option("--visible", o->visible_dir, "Offline: a folder of CCD target images");
  c->add_option("--infrared", o->infrared_dir, "Offline: a folder of thermal target images");
  c->add_option("--visible-camera", o->visible_camera, "Offline: the CCD camera's identity");
  c->add_option("--infrared-camera", o->infrared_camera, "Offline: the thermal camera's identity");
  c->add_option("--sweep", o->sweep_deg, "Turntable angles to measure at (degrees)")
      ->delimiter(',');
  c->add_option("--frames", o->frames, "Frames averaged per target position")
      ->check(within(averaged_frames));
  c->add_option("--model", o->model, "translation, similarity, affine or auto");
  c->add_option("--group-px", o->group_px,
                "Offline: consecutive targets this close are one position")
      ->capture_default_str();
  c->add_flag("--virtual-clock", o->virtual_clock, "Simulated rig: on a virtual clock");
  c->callback([o] { calibrate(*o); });

  auto a = std::make_shared<AlignOptions>();
  CLI::App* al = app.add_subcommand(
      "align", "Estimate the shift that maps a thermal image onto its CCD image, from edges");
  al->add_option("--visible", a->visible, "The CCD image")->required();
  al->add_option("--infrared", a->infrared, "The thermal image")->required();
  al->add_option("--json", a->json, "Write {\"dx\",\"dy\",\"confidence\"} to this file");
  al->add_option("--search", a->search_px, "Largest shift looked for, in pixels")
      ->capture_default_str()
      ->check(within(drift_search_px));
  al->add_option("--decimation", a->decimation,
                 "Estimate at 1/N of the size, as the rig loop does (calibration.drift_decimation)")
      ->capture_default_str()
      ->check(within(drift_decimation));
  al->callback([a] { align(*a); });
}

}  // namespace rgbt::app
