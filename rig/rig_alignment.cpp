// Measuring the collimator target through the rig's cameras, fitting the calibration, and the
// start-up check on the stored one.
#include "rig/rig_alignment.h"

#include <chrono>
#include <iostream>
#include <stdexcept>

#include "base/json.h"
#include "calibration/calibration_file.h"
#include "calibration/collimator_target.h"
#include "drivers/camera/frame_conversion.h"
#include "rig/simulated_rig.h"

namespace rgbt::rig {
namespace {

constexpr std::int64_t frame_wait_ns = 2'000'000'000;

// What the detector reads: the raw counts of a 16-bit or grey camera, BGR for the rest.
cv::Mat frame_image(const drivers::CameraFrame& frame) {
  auto* data = const_cast<std::uint8_t*>(frame.data);
  if (frame.format == drivers::PixelFormat::y16)
    return cv::Mat(frame.height, frame.width, CV_16UC1, data, frame.stride).clone();
  if (frame.format == drivers::PixelFormat::grey)
    return cv::Mat(frame.height, frame.width, CV_8UC1, data, frame.stride).clone();
  cv::Mat bgr(frame.height, frame.width, CV_8UC3);
  drivers::to_bgr(frame, bgr);
  return bgr;
}

// The next frame exposed at or after `not_before_ns` (older ones were queued while the table
// moved).
cv::Mat grab(drivers::Camera& camera, rt::Clock& clock, std::int64_t not_before_ns) {
  drivers::CameraFrame frame;
  while (true) {
    const drivers::NextStatus status = camera.next(clock.now_ns() + frame_wait_ns, frame);
    if (status == drivers::NextStatus::timeout)
      throw std::runtime_error(camera.identity() + ": no frame within 2 s");
    if (status == drivers::NextStatus::lost)
      throw std::runtime_error(camera.identity() + ": the stream ended");
    const bool stale = frame.timestamp_ns < not_before_ns;
    cv::Mat image = stale ? cv::Mat() : frame_image(frame);
    camera.release(frame);
    if (!stale) return image;
  }
}

calibration::AveragedTarget averaged(const std::vector<calibration::TargetDetection>& seen,
                                     const std::string& first_reason, int frames,
                                     const drivers::Camera& camera) {
  if (static_cast<int>(seen.size()) * 2 <= frames)
    throw std::runtime_error(camera.identity() + ": the target was found in " +
                             std::to_string(seen.size()) + " of " + std::to_string(frames) +
                             " frames: " + first_reason);
  return calibration::average_detections(seen);
}

std::int64_t unix_now_s() {
  return std::chrono::duration_cast<std::chrono::seconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// Seen in both bands in one pair, clearly: the collimator is in front of the cameras.
bool target_in_view(drivers::Camera& ccd, drivers::Camera& thermal, rt::Clock& clock,
                    const CalibrationSettings& settings) {
  calibration::TargetSpec clear = settings.target;
  clear.min_contrast_sigma *= 2.0;
  const std::int64_t now = clock.now_ns();
  return calibration::detect_target(grab(ccd, clock, now), clear).found &&
         calibration::detect_target(grab(thermal, clock, now), clear).found;
}

std::string session_block(const RigSettings& config, const calibration::AlignmentModel& model,
                          const std::vector<std::string>& problems, bool measured, bool forced) {
  std::string y = "calibration:\n";
  y += "  file: " + base::json_string(config.calibration.file) + "\n";
  y += "  model: " + std::string(calibration::to_string(model.kind)) + "\n";
  y += "  matrix: " + matrix_text(model) + "\n";
  y += "  measured_at_start: " + std::string(measured ? "true" : "false") + "\n";
  y += "  forced: " + std::string(forced ? "true" : "false") + "\n";
  y += "  problems: [";
  for (std::size_t i = 0; i < problems.size(); ++i)
    y += (i ? ", " : "") + base::json_string(problems[i]);
  return y + "]\n";
}

}  // namespace

calibration::CalibrationPoint point_from(const calibration::AveragedTarget& visible,
                                         const calibration::AveragedTarget& infrared) {
  calibration::CalibrationPoint point;
  point.pair = {{infrared.x, infrared.y}, {visible.x, visible.y}};
  point.frames = std::min(visible.frames_used, infrared.frames_used);
  point.spread_px = std::max(visible.spread_px, infrared.spread_px);
  return point;
}

calibration::CalibrationPoint measure_target(drivers::Camera& ccd, drivers::Camera& thermal,
                                             rt::Clock& clock,
                                             const CalibrationSettings& settings) {
  std::vector<calibration::TargetDetection> visible;
  std::vector<calibration::TargetDetection> infrared;
  std::string visible_reason;
  std::string infrared_reason;
  const std::int64_t from = clock.now_ns();
  for (int i = 0; i < settings.frames; ++i) {
    const calibration::DetectionResult v =
        calibration::detect_target(grab(ccd, clock, from), settings.target);
    const calibration::DetectionResult ir =
        calibration::detect_target(grab(thermal, clock, from), settings.target);
    if (v.found) visible.push_back(v.target);
    if (ir.found) infrared.push_back(ir.target);
    if (!v.found && visible_reason.empty()) visible_reason = v.reason;
    if (!ir.found && infrared_reason.empty()) infrared_reason = ir.reason;
  }
  const calibration::AveragedTarget v = averaged(visible, visible_reason, settings.frames, ccd);
  return point_from(v, averaged(infrared, infrared_reason, settings.frames, thermal));
}

calibration::CameraSizes camera_sizes(const drivers::Camera& ccd, const drivers::Camera& thermal) {
  return {ccd.granted().width, ccd.granted().height, thermal.granted().width,
          thermal.granted().height};
}

calibration::Calibration fit_calibration(std::vector<calibration::CalibrationPoint> points,
                                         const CalibrationSettings& settings,
                                         const std::string& visible_camera,
                                         const std::string& infrared_camera,
                                         const calibration::CameraSizes& sizes) {
  const calibration::AlignmentKind kind =
      settings.model != "auto" ? calibration::alignment_kind_named(settings.model)
      : points.size() < 3      ? calibration::AlignmentKind::translation
                               : calibration::AlignmentKind::similarity;
  std::vector<calibration::TargetPair> pairs;
  for (const calibration::CalibrationPoint& p : points) pairs.push_back(p.pair);
  const calibration::AlignmentFit fit = calibration::fit_alignment(pairs, kind);
  calibration::Calibration c;
  c.model = fit.model;
  c.rms_px = fit.rms_px;
  for (std::size_t i = 0; i < points.size(); ++i) points[i].residual_px = fit.residuals_px[i];
  c.points = std::move(points);
  c.created_s = unix_now_s();
  c.visible_camera = visible_camera;
  c.infrared_camera = infrared_camera;
  c.software_version = RGBT_VERSION;
  c.width = sizes.width;
  c.height = sizes.height;
  c.thermal_width = sizes.thermal_width;
  c.thermal_height = sizes.thermal_height;
  return c;
}

calibration::Calibration calibrate_rig(drivers::Camera& ccd, drivers::Camera& thermal,
                                       drivers::Turntable& table, rt::Clock& clock,
                                       const CalibrationSettings& settings) {
  std::vector<calibration::CalibrationPoint> points;
  const std::vector<double> angles =
      settings.sweep_deg.empty() ? std::vector<double>{table.angle_deg()} : settings.sweep_deg;
  for (const double angle : angles) {
    if (!settings.sweep_deg.empty()) drivers::move_and_wait(table, clock, angle, 60'000'000'000);
    clock.sleep_until_ns(clock.now_ns() + static_cast<std::int64_t>(settings.settle_s * 1e9));
    calibration::CalibrationPoint point = measure_target(ccd, thermal, clock, settings);
    point.table_deg = table.angle_deg();
    points.push_back(point);
  }
  return fit_calibration(std::move(points), settings, ccd.identity(), thermal.identity(),
                         camera_sizes(ccd, thermal));
}

AlignmentInForce check_alignment_at_start(const RigSettings& config, drivers::Camera& ccd,
                                          drivers::Camera& thermal, rt::Clock& clock,
                                          const StartupCheck& check, const ShowCollimator& show) {
  const CalibrationSettings& settings = config.calibration;
  AlignmentInForce in_force;
  std::vector<std::string> problems;
  const bool aligned_by_construction =
      config.simulated && config.sim.misalign_x_px == 0.0 && config.sim.misalign_y_px == 0.0;
  calibration::Calibration stored;
  bool have = false;
  if (settings.file.empty()) {
    if (!aligned_by_construction)
      problems.emplace_back("no calibration: calibration.file names none");
  } else {
    try {
      stored = calibration::load_calibration(settings.file);
      have = true;
    } catch (const std::exception& e) {
      problems.emplace_back(e.what());
    }
  }
  if (aligned_by_construction) in_force.model = simulated_lens_alignment(config.sim);
  if (have) {
    for (std::string& p :
         calibration::check_calibration(stored, ccd.identity(), thermal.identity(),
                                        camera_sizes(ccd, thermal), unix_now_s(), settings.policy)
             .problems)
      problems.push_back(settings.file + ": " + p);
    in_force.model = stored.model;
  }
  bool measured = false;
  if (have && show && check.measure) show(true);
  if (have && (check.measure || target_in_view(ccd, thermal, clock, settings))) {
    const calibration::CalibrationPoint seen = measure_target(ccd, thermal, clock, settings);
    for (std::string& p :
         calibration::compare_measurement(stored, seen.pair, settings.policy).problems)
      problems.push_back(std::move(p));
    measured = true;
  }
  if (have && show && check.measure) show(false);
  if (!problems.empty()) {
    std::string text = "the alignment check failed:";
    for (const std::string& p : problems) text += "\n  - " + p;
    if (have)
      text += "\n  stored calibration: offset " +
              calibration::offset_text({stored.model.dx(), stored.model.dy()}) +
              ", made by rgbt-rig " + stored.software_version;
    text += "\nrecalibrate with the collimator in view: rgbt-rig calibrate" +
            (check.config_file.empty() ? std::string() : " --config " + check.config_file) +
            " --out CALIB.yaml, and set calibration.file (or pass --force to track anyway)";
    if (!check.force) throw std::runtime_error(text);
    std::cerr << "rgbt-rig: warning: " << text
              << "\n--force: tracking anyway; the session says so\n";
  }
  in_force.session_yaml =
      session_block(config, in_force.model, problems, measured, check.force && !problems.empty());
  return in_force;
}

}  // namespace rgbt::rig
