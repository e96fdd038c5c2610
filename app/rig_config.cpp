// Reading the rig's YAML configuration, key by key, with its line in every error.
#include "app/rig_config.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "app/input_limits.h"
#include "base/yaml_reader.h"
#include "tracker/registry.h"

namespace rgbt::app {

using base::Field;
using base::Reader;
using op::ConsoleSettings;
using op::listen_port;
using op::listenable_address;
using op::min_token_chars;
using rig::CalibrationSettings;

namespace {

// The bounds of the settings that only the configuration holds; those the command line shares
// are in app/input_limits.h.
const Range line_offset{0, 65535, "a line's offset on its chip"};
const Range cycle_ms{0.1, 1000,
                     "0.1: the fewest a cycle's fixed work needs; 1000: a cycle a second"};
const Range delay_ms{0, 1000, "from none to a second"};
const Range stall_window_ms{0, 60'000, "up to a minute without frames", true};
const Range miss_count{1, 1'000'000, "at least one missed deadline"};
const Range counts16{0, 65535, "a 16-bit thermal count"};
const Range smoothing{0, 1, "the weight of each new frame: 0 would never follow", true};
const Range table_deg{-360, 360, "within a turn either way"};
const Range rate_deg_s{0, 3600, "positive; ten turns a second is no turntable", true};
const Range sweep_span_deg{0, 340, "within the soft limits' default span", true};
const Range accel_deg_s2{0, 100'000, "positive", true};
const Range servo_gain{
    0, 100, "deg/s per degree: negative turns away from the target, 0 never moves", true};
const Range servo_integral_gain{0, 100, "deg/s per degree·second; 0: no integral"};
const Range small_deg{0, 10, "degrees"};
const Range small_rate_deg_s{0, 600, "deg/s"};
const Range seconds{0, 60, "up to a minute"};
const Range pixels{0, 100, "pixels", true};
const Range misalign_px{-1000, 1000, "pixels"};
const Range celsius{-273.15, 1000, "degrees Celsius"};

std::vector<Field> camera_fields(Reader& r, drivers::CameraConfig& c) {
  return {{"device", r.value(c.device)},
          {"width", r.value(c.width, frame_side_px)},
          {"height", r.value(c.height, frame_side_px)},
          {"fps", r.value(c.fps, camera_fps)},
          {"buffers", r.value(c.buffers, camera_buffers)},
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
          {"offset", r.value(l.offset, line_offset)},
          {"name", r.value(l.name)},
          {"active_low", r.value(l.active_low)}};
}

std::function<void(const YAML::Node&)> rt_section(Reader& r, std::string path, rt::RtRequest& rt) {
  return [&r, path, &rt](const YAML::Node& n) {
    r.section(n, path,
              {{"fifo_priority", r.value(rt.fifo_priority, fifo_priority)},
               {"lock_memory", r.value(rt.lock_memory)},
               {"cpu", r.value(rt.cpu, cpu_number)}});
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
             {"tolerance_px", r.value(c.policy.tolerance_px, pixels)},
             {"max_age_days", r.value(c.policy.max_age_days, {0, 36'500, "up to a century"})},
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
             {"frames", r.value(c.frames, averaged_frames)},
             {"sweep_deg", r.value(c.sweep_deg)},
             {"settle_s", r.value(c.settle_s, seconds)},
             {"target",
              [&](const YAML::Node& v) {
                r.section(
                    v, "calibration.target",
                    {{"shape", choice<calibration::TargetShape>(
                                   r, t.shape,
                                   {{"spot", calibration::TargetShape::spot},
                                    {"cross", calibration::TargetShape::cross}})},
                     {"polarity", choice<calibration::TargetPolarity>(
                                      r, t.polarity,
                                      {{"bright", calibration::TargetPolarity::bright},
                                       {"dark", calibration::TargetPolarity::dark}})},
                     {"min_contrast_sigma",
                      r.value(t.min_contrast_sigma, {0, 1000, "noise sigmas", true})},
                     {"full_scale", r.value(t.full_scale, counts16)},
                     {"max_saturated_fraction", r.value(t.max_saturated_fraction, fraction)}});
              }},
             {"drift_every", r.value(c.drift_every, {0, 1'000'000, "cycles; 0: never"})},
             {"drift_smoothing", r.value(c.drift_smoothing, smoothing)},
             {"drift_search_px", r.value(c.drift_search_px, drift_search_px)},
             {"drift_decimation", r.value(c.drift_decimation, drift_decimation)},
             {"drift_max_motion_px", r.value(c.drift_max_motion_px, {0, 100, "pixels"})}});
}

// A token is sent in headers and compared byte by byte: printable, no spaces, long enough.
void check_console_token(Reader& r, const YAML::Node& n, const std::string& token) {
  if (token.size() < min_token_chars)
    r.fail(n, "console.token: " + std::to_string(token.size()) + " characters; at least " +
                  std::to_string(min_token_chars) + " (a shorter token can be guessed)");
  for (const char ch : token)
    if (ch <= ' ' || ch > '~')
      r.fail(n, "console.token: printable ASCII without spaces only (it travels in a header)");
}

void read_console_settings(Reader& r, const YAML::Node& n, ConsoleSettings& c) {
  r.section(n, "console",
            {{"address",
              [&r, &c](const YAML::Node& a) {
                r.value(c.address)(a);
                if (!listenable_address(c.address))
                  r.fail(a, "console.address: \"" + c.address +
                                "\" is not an IPv4 or IPv6 address (127.0.0.1, 0.0.0.0, ::1)");
              }},
             {"port", r.value(c.port, listen_port)},
             {"view_fps", r.value(c.view_fps, {0, 30, "frames a second; a camera's rate", true})},
             {"view_width", r.value(c.view_width, {64, 4096, "pixels"})},
             {"max_viewers", r.value(c.max_viewers, {1, 64, "streams at once"})},
             {"jog_rate_deg_s", r.value(c.jog_rate_deg_s, rate_deg_s)},
             {"token",
              [&r, &c](const YAML::Node& t) {
                r.value(c.token)(t);
                check_console_token(r, t, c.token);
              }},
             {"token_file", r.value(c.token_file)},
             {"record_root", r.value(c.record_root)},
             {"cpu", r.value(c.cpu, cpu_number)},
             {"read_only_without_token", r.value(c.read_only_without_token)}});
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
  r.section(
      root, "",
      {{"rig", choice<bool>(r, c.simulated, {{"sim", true}, {"hardware", false}})},
       {"tracker",
        [&r, &c](const YAML::Node& n) {
          r.value(c.tracker)(n);
          try {
            check_tracker_name(c.tracker);
          } catch (const std::invalid_argument& e) {
            r.fail(n, "tracker: " + std::string(e.what()));
          }
        }},
       {"start_box",
        [&r, &c](const YAML::Node& n) {
          r.section(n, "start_box",
                    {{"x", r.value(c.start_box.x, {1, 4096, "1-based pixels"})},
                     {"y", r.value(c.start_box.y, {1, 4096, "1-based pixels"})},
                     {"w", r.value(c.start_box.w,
                                   {0, 4096, "pixels; 0: wait for the operator's target"})},
                     {"h", r.value(c.start_box.h,
                                   {0, 4096, "pixels; 0: wait for the operator's target"})}});
        }},
       {"loop",
        [&](const YAML::Node& n) {
          double period_ms = static_cast<double>(c.loop.period_ns) / 1e6;
          double skew_ms = static_cast<double>(c.loop.skew_ns) / 1e6;
          double thermal_age_ms = static_cast<double>(c.loop.thermal_max_age_ns) / 1e6;
          double phase_ms = static_cast<double>(c.loop.phase_ns) / 1e6;
          double stall_ms = static_cast<double>(c.loop.camera_stall_ns) / 1e6;
          r.section(n, "loop",
                    {{"period_ms", r.value(period_ms, cycle_ms)},
                     {"skew_ms", r.value(skew_ms, delay_ms)},
                     {"thermal_max_age_ms", r.value(thermal_age_ms, delay_ms)},
                     {"phase_ms", r.value(phase_ms, delay_ms)},
                     {"camera_stall_ms", r.value(stall_ms, stall_window_ms)},
                     {"degrade_after_misses", r.value(c.loop.degrade_after, miss_count)},
                     {"stop_after_misses", r.value(c.loop.stop_after, miss_count)},
                     {"on_lost", choice<rig::OnLost>(
                                     r, c.loop.wait.on_lost,
                                     {{"hold", rig::OnLost::hold}, {"sweep", rig::OnLost::sweep}})},
                     {"sweep_rate_deg_s", r.value(c.loop.wait.sweep_rate_deg_s, rate_deg_s)},
                     {"sweep_span_deg", r.value(c.loop.wait.sweep_span_deg, sweep_span_deg)},
                     {"rt", rt_section(r, "loop.rt", c.rt)},
                     {"capture_rt", rt_section(r, "loop.capture_rt", c.capture_rt)},
                     {"step_rt", rt_section(r, "loop.step_rt", c.step_rt)}});
          c.loop.period_ns = static_cast<std::int64_t>(period_ms * 1e6);
          c.loop.skew_ns = static_cast<std::int64_t>(skew_ms * 1e6);
          c.loop.thermal_max_age_ns = static_cast<std::int64_t>(thermal_age_ms * 1e6);
          c.loop.phase_ns = static_cast<std::int64_t>(phase_ms * 1e6);
          c.loop.camera_stall_ns = static_cast<std::int64_t>(stall_ms * 1e6);
        }},
       {"cameras",
        [&](const YAML::Node& n) {
          r.section(
              n, "cameras",
              {{"visible",
                [&](const YAML::Node& v) {
                  r.section(v, "cameras.visible", camera_fields(r, c.visible));
                }},
               {"infrared",
                [&](const YAML::Node& v) {
                  std::vector<Field> fields = camera_fields(r, c.infrared);
                  fields.push_back(
                      {"packing", choice(r, c.infrared.packing,
                                         {{"plain", drivers::FramePacking::plain},
                                          {"counts_below_picture",
                                           drivers::FramePacking::counts_below_picture}})});
                  r.section(v, "cameras.infrared", fields);
                }},
               {"hfov_deg", r.value(c.hfov_deg, field_of_view_deg)},
               {"thermal_mapping", [&](const YAML::Node& v) {
                  r.section(
                      v, "cameras.thermal_mapping",
                      {{"mode", choice<drivers::ThermalMapping::Mode>(
                                    r, m.mode,
                                    {{"fixed", drivers::ThermalMapping::Mode::fixed},
                                     {"automatic", drivers::ThermalMapping::Mode::automatic}})},
                       {"low", r.value(m.low, counts16)},
                       {"high", r.value(m.high, counts16)},
                       {"low_percentile", r.value(m.low_percentile, fraction)},
                       {"high_percentile", r.value(m.high_percentile, fraction)},
                       {"smoothing", r.value(m.smoothing, smoothing)},
                       {"counts", choice(r, c.counts_per_kelvin,
                                         {{"raw", 0}, {"kelvin_x100", 100}, {"kelvin_x10", 10}})},
                       {"low_c", r.value(c.mapping_low_c, celsius)},
                       {"high_c", r.value(c.mapping_high_c, celsius)}});
                }}});
        }},
       {"gpio", [&](const YAML::Node& n) { r.section(n, "gpio", gpio); }},
       {"turntable",
        [&](const YAML::Node& n) {
          r.section(
              n, "turntable",
              {{"full_steps_per_turn", r.value(t.full_steps_per_turn, {1, 100'000, "motor steps"})},
               {"microsteps", r.value(t.microsteps, {1, 256, "drivers stop at 256"})},
               {"gear_ratio", r.value(t.gear_ratio, {0, 1000, "motor turns per table turn", true})},
               {"max_rate_deg_s", r.value(t.max_rate_deg_s, rate_deg_s)},
               {"max_accel_deg_s2", r.value(t.max_accel_deg_s2, accel_deg_s2)},
               {"soft_min_deg", r.value(t.soft_min_deg, table_deg)},
               {"soft_max_deg", r.value(t.soft_max_deg, table_deg)},
               {"step_pulse_ns", r.value(t.step_pulse_ns, {0, 1e6, "up to a millisecond"})},
               {"dir_setup_ns", r.value(t.dir_setup_ns, {0, 1e6, "up to a millisecond"})},
               {"homing_rate_deg_s", r.value(t.homing_rate_deg_s, rate_deg_s)},
               {"homing_direction", r.value(t.homing_direction)},
               {"home_angle_deg", r.value(t.home_angle_deg, table_deg)},
               {"home_on_limit_switch", r.value(t.home_on_limit_switch)}});
          try {
            t.validate();
          } catch (const std::invalid_argument& e) {
            // "turntable: FIELD why": the error goes on FIELD's line.
            const std::string what = e.what();
            const std::size_t from = what.find(' ') + 1;
            r.fail_at("turntable." + what.substr(from, what.find(' ', from) - from), n, what);
          }
        }},
       {"servo",
        [&](const YAML::Node& n) {
          r.section(n, "servo",
                    {{"kp", r.value(s.kp, servo_gain)},
                     {"ki", r.value(s.ki, servo_integral_gain)},
                     {"deadband_deg", r.value(s.deadband_deg, small_deg)},
                     {"settle_rate_deg_s", r.value(s.settle_rate_deg_s, small_rate_deg_s)},
                     {"max_rate_deg_s", r.value(s.max_rate_deg_s, rate_deg_s)},
                     {"max_accel_deg_s2", r.value(s.max_accel_deg_s2, accel_deg_s2)},
                     {"max_integral_deg_s", r.value(s.max_integral_deg_s, small_rate_deg_s)},
                     {"min_confidence", r.value(s.min_confidence, fraction)},
                     {"hold_s", r.value(s.hold_s, seconds)}});
        }},
       {"sim",
        [&](const YAML::Node& n) {
          r.section(n, "sim",
                    {{"scenario", choice<rig::SimScenario>(r, c.sim.scenario,
                                                           {{"walk", rig::SimScenario::walk},
                                                            {"leaves", rig::SimScenario::leaves}})},
                     {"width", r.value(c.sim.width, frame_side_px)},
                     {"height", r.value(c.sim.height, frame_side_px)},
                     {"seed", r.value(c.sim.seed)},
                     {"pairs_folder", r.value(c.sim.pairs_folder)},
                     {"start_angle_deg", r.value(c.sim.start_angle_deg, table_deg)},
                     {"hfov_deg", r.value(c.sim.hfov_deg, field_of_view_deg)},
                     {"thermal_width", r.value(c.sim.thermal_width, thermal_side_px)},
                     {"thermal_height", r.value(c.sim.thermal_height, thermal_side_px)},
                     {"thermal_fps", r.value(c.sim.thermal_fps, thermal_fps)},
                     {"thermal_hfov_deg", r.value(c.sim.thermal_hfov_deg, thermal_hfov_deg)},
                     {"misalign_x_px", r.value(c.sim.misalign_x_px, misalign_px)},
                     {"misalign_y_px", r.value(c.sim.misalign_y_px, misalign_px)},
                     {"dropout_probability", r.value(c.sim.dropout_probability, probability)},
                     {"thermal_lag_ms", r.value(c.sim.thermal_lag_ms, delay_ms)},
                     {"collimator_bearing_deg", r.value(c.sim.collimator_bearing_deg, table_deg)},
                     {"collimator_row", r.value(c.sim.collimator_row, fraction)}});
        }},
       {"calibration",
        [&](const YAML::Node& n) { read_calibration_settings(r, n, c.calibration); }},
       {"console", [&](const YAML::Node& n) { read_console_settings(r, n, c.console); }}});
}

std::string number(double v) {
  std::ostringstream text;
  text << v;
  return text.str();
}

// A fixed mapping given in degrees Celsius, as the radiometric counts that stand for them.
void map_degrees_to_counts(const Reader& r, const YAML::Node& root, RigConfig& c) {
  const bool low = !std::isnan(c.mapping_low_c);
  const bool high = !std::isnan(c.mapping_high_c);
  if (!low && !high) return;
  const std::string key = low ? "cameras.thermal_mapping.low_c" : "cameras.thermal_mapping.high_c";
  const auto refuse = [&](const std::string& why) {
    r.fail_at(key, root, "cameras.thermal_mapping: " + why);
  };
  if (c.counts_per_kelvin == 0)
    refuse("low_c and high_c need radiometric counts (counts: kelvin_x100 or kelvin_x10)");
  if (!low || !high) refuse("low_c and high_c come together");
  if (r.gave("cameras.thermal_mapping.low") || r.gave("cameras.thermal_mapping.high"))
    refuse("low and high in counts, or low_c and high_c in degrees: not both");
  if (c.thermal_mapping.mode != drivers::ThermalMapping::Mode::fixed)
    refuse("low_c and high_c set a fixed mapping (mode: fixed)");
  const auto counts = [&](double degrees) {
    const double value = std::round((degrees + 273.15) * c.counts_per_kelvin);
    if (!counts16.holds(value))
      refuse(number(degrees) + " C is " + number(value) + " counts, outside a 16-bit count");
    return static_cast<int>(value);
  };
  c.thermal_mapping.low = counts(c.mapping_low_c);
  c.thermal_mapping.high = counts(c.mapping_high_c);
}

// What no single key shows: pairs in order, the start box inside the frame, the calibration's
// sweep within the table's soft limits.
void check_across(const Reader& r, const YAML::Node& root, const RigConfig& c) {
  const drivers::ThermalMapping& m = c.thermal_mapping;
  if (m.low >= m.high)
    r.fail_at("cameras.thermal_mapping.high", root,
              "cameras.thermal_mapping: low (" + std::to_string(m.low) + ") must be below high (" +
                  std::to_string(m.high) + ")");
  if (m.low_percentile >= m.high_percentile)
    r.fail_at("cameras.thermal_mapping.high_percentile", root,
              "cameras.thermal_mapping: low_percentile (" + number(m.low_percentile) +
                  ") must be below high_percentile (" + number(m.high_percentile) + ")");
  if (c.infrared.packing == drivers::FramePacking::counts_below_picture &&
      c.infrared.format != drivers::PixelFormat::y16)
    r.fail_at("cameras.infrared.format", root,
              "cameras.infrared: packing counts_below_picture carries 16-bit counts: format Y16, "
              "not " +
                  drivers::to_string(c.infrared.format));
  const Box& b = c.start_box;
  const int width = c.simulated ? c.sim.width : c.visible.width;
  const int height = c.simulated ? c.sim.height : c.visible.height;
  if ((b.w > 0 || b.h > 0) &&
      (b.w <= 0 || b.h <= 0 || b.x + b.w - 1 > width || b.y + b.h - 1 > height))
    r.fail_at("start_box.x", root,
              "start_box: x " + number(b.x) + ", y " + number(b.y) + ", w " + number(b.w) + ", h " +
                  number(b.h) + " does not lie inside the " + std::to_string(width) + "x" +
                  std::to_string(height) + " frame (1-based; w and h both positive)");
  for (const auto& [key, side] : {std::pair{"sim.thermal_width", c.sim.thermal_width},
                                  std::pair{"sim.thermal_height", c.sim.thermal_height}})
    if (side != 0 && !frame_side_px.holds(side))
      r.fail_at(key, root,
                std::string(key) + ": " + frame_side_px.refusal(std::to_string(side)) +
                    "; 0 takes the CCD's");
  for (const double deg : c.calibration.sweep_deg)
    if (deg < c.turntable.soft_min_deg || deg > c.turntable.soft_max_deg)
      r.fail_at(
          "calibration.sweep_deg", root,
          "calibration.sweep_deg: " + number(deg) + " lies outside the turntable's soft limits [" +
              number(c.turntable.soft_min_deg) + ", " + number(c.turntable.soft_max_deg) + "]");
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
  return parse_rig_config(base::read_yaml_text(file, "the configuration"), file.string());
}

RigConfig parse_rig_config(const std::string& text, const std::string& where) {
  RigConfig config = default_rig_config();
  config.text = text;
  const YAML::Node root = base::parse_yaml_text(text, where, "the configuration");
  if (root.IsNull()) return config;  // an empty file: every default
  Reader reader(where);
  read_root(reader, root, config);
  map_degrees_to_counts(reader, root, config);
  check_across(reader, root, config);
  return config;
}

}  // namespace rgbt::app
