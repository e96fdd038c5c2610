// Reading the rig's YAML configuration, key by key, with its line in every error.
#include "app/rig_config.h"

#include <stdexcept>
#include <vector>

#include "app/yaml_reader.h"

namespace rgbt::app {
namespace {

std::vector<Field> camera_fields(Reader& r, drivers::CameraConfig& c) {
  return {{"device", r.value(c.device)},
          {"width", r.value(c.width)},
          {"height", r.value(c.height)},
          {"fps", r.value(c.fps)},
          {"buffers", r.value(c.buffers)},
          {"format", [&r, &c](const YAML::Node& n) {
             try {
               c.format = drivers::pixel_format_named(n.as<std::string>());
             } catch (const std::exception& e) {
               r.fail(n, r.where() + ": " + e.what());
             }
           }}};
}

std::vector<Field> line_fields(Reader& r, drivers::GpioLineConfig& l) {
  return {{"chip", r.value(l.chip)},
          {"offset", r.value(l.offset)},
          {"name", r.value(l.name)},
          {"active_low", r.value(l.active_low)}};
}

std::function<void(const YAML::Node&)> rt_section(Reader& r, std::string path, rt::RtRequest& rt) {
  return [&r, path, &rt](const YAML::Node& n) {
    r.section(n, path,
              {{"fifo_priority", r.value(rt.fifo_priority)},
               {"lock_memory", r.value(rt.lock_memory)},
               {"cpu", r.value(rt.cpu)}});
  };
}

// `text` is one of `names`; its index, or the failure naming the choices.
template <typename Choice>
std::function<void(const YAML::Node&)> choice(Reader& r, Choice& out,
                                              std::vector<std::pair<std::string, Choice>> names) {
  return [&r, &out, names](const YAML::Node& n) {
    std::string known;
    for (const auto& [name, value] : names) {
      if (n.as<std::string>() == name) {
        out = value;
        return;
      }
      known += (known.empty() ? "" : " or ") + name;
    }
    r.fail(n, r.where() + ": \"" + n.as<std::string>() + "\" is not " + known);
  };
}

void read_calibration_settings(Reader& r, const YAML::Node& n, CalibrationSettings& c) {
  calibration::TargetSpec& t = c.target;
  r.section(n, "calibration",
            {{"file", r.value(c.file)},
             {"tolerance_px", r.value(c.policy.tolerance_px)},
             {"max_age_days", r.value(c.policy.max_age_days)},
             {"model",
              [&r, &c](const YAML::Node& m) {
                c.model = m.as<std::string>();
                if (c.model == "auto") return;
                try {
                  calibration::alignment_kind_named(c.model);
                } catch (const std::invalid_argument& e) {
                  r.fail(m, "calibration.model: " + std::string(e.what()) + " (or auto)");
                }
              }},
             {"frames", r.value(c.frames)},
             {"sweep_deg", r.value(c.sweep_deg)},
             {"settle_s", r.value(c.settle_s)},
             {"target",
              [&](const YAML::Node& v) {
                r.section(v, "calibration.target",
                          {{"shape", choice<calibration::TargetShape>(
                                         r, t.shape,
                                         {{"spot", calibration::TargetShape::spot},
                                          {"cross", calibration::TargetShape::cross}})},
                           {"polarity", choice<calibration::TargetPolarity>(
                                            r, t.polarity,
                                            {{"bright", calibration::TargetPolarity::bright},
                                             {"dark", calibration::TargetPolarity::dark}})},
                           {"min_contrast_sigma", r.value(t.min_contrast_sigma)},
                           {"full_scale", r.value(t.full_scale)},
                           {"max_saturated_fraction", r.value(t.max_saturated_fraction)}});
              }},
             {"drift_every", r.value(c.drift_every)},
             {"drift_smoothing", r.value(c.drift_smoothing)},
             {"drift_search_px", r.value(c.drift_search_px)},
             {"drift_decimation", r.value(c.drift_decimation)},
             {"drift_max_motion_px", r.value(c.drift_max_motion_px)}});
  if (c.frames < 1) r.fail(n, "calibration.frames: must be at least 1");
  if (c.policy.tolerance_px <= 0) r.fail(n, "calibration.tolerance_px: must be positive");
}

void read_root(Reader& r, const YAML::Node& root, RigConfig& c) {
  std::vector<Field> gpio = {
      {"consumer", r.value(c.gpio.consumer)},
      {"backend", choice<bool>(r, c.gpio_fake, {{"libgpiod", false}, {"fake", true}})}};
  for (const drivers::GpioLine line : drivers::all_gpio_lines) {
    std::string name(drivers::to_string(line));
    for (char& ch : name) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    gpio.push_back({name, [&r, &c, line, name](const YAML::Node& n) {
                      r.section(n, "gpio." + name, line_fields(r, c.gpio[line]));
                    }});
  }
  drivers::TurntableMechanics& t = c.turntable;
  drivers::ServoConfig& s = c.servo;
  drivers::ThermalMapping& m = c.thermal_mapping;
  r.section(root, "",
            {{"rig", choice<bool>(r, c.simulated, {{"sim", true}, {"hardware", false}})},
             {"tracker", r.value(c.tracker)},
             {"start_box",
              [&r, &c](const YAML::Node& n) {
                r.section(n, "start_box",
                          {{"x", r.value(c.start_box.x)},
                           {"y", r.value(c.start_box.y)},
                           {"w", r.value(c.start_box.w)},
                           {"h", r.value(c.start_box.h)}});
              }},
             {"loop",
              [&](const YAML::Node& n) {
                double period_ms = static_cast<double>(c.loop.period_ns) / 1e6;
                double skew_ms = static_cast<double>(c.loop.skew_ns) / 1e6;
                double phase_ms = static_cast<double>(c.loop.phase_ns) / 1e6;
                double stall_ms = static_cast<double>(c.loop.camera_stall_ns) / 1e6;
                r.section(n, "loop",
                          {{"period_ms", r.value(period_ms)},
                           {"skew_ms", r.value(skew_ms)},
                           {"phase_ms", r.value(phase_ms)},
                           {"camera_stall_ms", r.value(stall_ms)},
                           {"degrade_after_misses", r.value(c.loop.degrade_after)},
                           {"stop_after_misses", r.value(c.loop.stop_after)},
                           {"rt", rt_section(r, "loop.rt", c.rt)},
                           {"capture_rt", rt_section(r, "loop.capture_rt", c.capture_rt)},
                           {"step_rt", rt_section(r, "loop.step_rt", c.step_rt)}});
                if (period_ms <= 0) r.fail(n, "loop.period_ms: must be positive");
                c.loop.period_ns = static_cast<std::int64_t>(period_ms * 1e6);
                c.loop.skew_ns = static_cast<std::int64_t>(skew_ms * 1e6);
                c.loop.phase_ns = static_cast<std::int64_t>(phase_ms * 1e6);
                c.loop.camera_stall_ns = static_cast<std::int64_t>(stall_ms * 1e6);
              }},
             {"cameras",
              [&](const YAML::Node& n) {
                r.section(n, "cameras",
                          {{"visible",
                            [&](const YAML::Node& v) {
                              r.section(v, "cameras.visible", camera_fields(r, c.visible));
                            }},
                           {"infrared",
                            [&](const YAML::Node& v) {
                              r.section(v, "cameras.infrared", camera_fields(r, c.infrared));
                            }},
                           {"hfov_deg", r.value(c.hfov_deg)},
                           {"thermal_mapping", [&](const YAML::Node& v) {
                              r.section(
                                  v, "cameras.thermal_mapping",
                                  {{"mode",
                                    choice<drivers::ThermalMapping::Mode>(
                                        r, m.mode,
                                        {{"fixed", drivers::ThermalMapping::Mode::fixed},
                                         {"automatic", drivers::ThermalMapping::Mode::automatic}})},
                                   {"low", r.value(m.low)},
                                   {"high", r.value(m.high)},
                                   {"low_percentile", r.value(m.low_percentile)},
                                   {"high_percentile", r.value(m.high_percentile)},
                                   {"smoothing", r.value(m.smoothing)}});
                            }}});
              }},
             {"gpio", [&](const YAML::Node& n) { r.section(n, "gpio", gpio); }},
             {"turntable",
              [&](const YAML::Node& n) {
                r.section(n, "turntable",
                          {{"full_steps_per_turn", r.value(t.full_steps_per_turn)},
                           {"microsteps", r.value(t.microsteps)},
                           {"gear_ratio", r.value(t.gear_ratio)},
                           {"max_rate_deg_s", r.value(t.max_rate_deg_s)},
                           {"max_accel_deg_s2", r.value(t.max_accel_deg_s2)},
                           {"soft_min_deg", r.value(t.soft_min_deg)},
                           {"soft_max_deg", r.value(t.soft_max_deg)},
                           {"step_pulse_ns", r.value(t.step_pulse_ns)},
                           {"dir_setup_ns", r.value(t.dir_setup_ns)},
                           {"homing_rate_deg_s", r.value(t.homing_rate_deg_s)},
                           {"homing_direction", r.value(t.homing_direction)},
                           {"home_angle_deg", r.value(t.home_angle_deg)},
                           {"home_on_limit_switch", r.value(t.home_on_limit_switch)}});
                try {
                  t.validate();
                } catch (const std::invalid_argument& e) {
                  r.fail(n, e.what());
                }
              }},
             {"servo",
              [&](const YAML::Node& n) {
                r.section(n, "servo",
                          {{"kp", r.value(s.kp)},
                           {"ki", r.value(s.ki)},
                           {"deadband_deg", r.value(s.deadband_deg)},
                           {"settle_rate_deg_s", r.value(s.settle_rate_deg_s)},
                           {"max_rate_deg_s", r.value(s.max_rate_deg_s)},
                           {"max_accel_deg_s2", r.value(s.max_accel_deg_s2)},
                           {"max_integral_deg_s", r.value(s.max_integral_deg_s)},
                           {"min_confidence", r.value(s.min_confidence)},
                           {"hold_s", r.value(s.hold_s)}});
              }},
             {"sim",
              [&](const YAML::Node& n) {
                r.section(n, "sim",
                          {{"width", r.value(c.sim.width)},
                           {"height", r.value(c.sim.height)},
                           {"seed", r.value(c.sim.seed)},
                           {"pairs_folder", r.value(c.sim.pairs_folder)},
                           {"start_angle_deg", r.value(c.sim.start_angle_deg)},
                           {"hfov_deg", r.value(c.sim.hfov_deg)},
                           {"misalign_x_px", r.value(c.sim.misalign_x_px)},
                           {"misalign_y_px", r.value(c.sim.misalign_y_px)},
                           {"dropout_probability", r.value(c.sim.dropout_probability)},
                           {"thermal_lag_ms", r.value(c.sim.thermal_lag_ms)},
                           {"collimator_bearing_deg", r.value(c.sim.collimator_bearing_deg)},
                           {"collimator_row", r.value(c.sim.collimator_row)}});
              }},
             {"calibration",
              [&](const YAML::Node& n) { read_calibration_settings(r, n, c.calibration); }}});
}

}  // namespace

RigConfig default_rig_config() {
  RigConfig c;
  c.visible.device = "/dev/video0";
  c.visible.format = drivers::PixelFormat::yuyv;
  c.infrared.device = "/dev/video1";
  c.infrared.format = drivers::PixelFormat::y16;
  return c;
}

RigConfig load_rig_config(const std::filesystem::path& file) {
  RigConfig config = default_rig_config();
  const YAML::Node root = load_yaml_file(file, "the configuration", &config.text);
  if (root.IsNull()) return config;  // an empty file: every default
  Reader reader(file.string());
  read_root(reader, root, config);
  return config;
}

}  // namespace rgbt::app
