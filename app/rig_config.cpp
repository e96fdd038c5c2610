// Reading the rig's YAML configuration, key by key, with its line in every error.
#include "app/rig_config.h"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace rgbt::app {
namespace {

// One key of a section and how to read its value.
struct Field {
  std::string key;
  std::function<void(const YAML::Node&)> read;
};

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& what) const {
    throw std::runtime_error(file_ + ":" + std::to_string(node.Mark().line + 1) + ": " + what);
  }

  // Reads every key of a map against its fields; a key with no field is an error.
  void section(const YAML::Node& node, const std::string& path, const std::vector<Field>& fields) {
    if (!node.IsMap()) fail(node, path + ": expected a map of keys");
    for (const auto& item : node) {
      const std::string key = item.first.as<std::string>();
      const Field* field = nullptr;
      for (const Field& f : fields) field = key == f.key ? &f : field;
      if (field == nullptr) {
        std::string known;
        for (const Field& f : fields) known += (known.empty() ? "" : ", ") + f.key;
        fail(item.first, "unknown key \"" + join(path, key) + "\" (known: " + known + ")");
      }
      where_ = join(path, key);
      field->read(item.second);
    }
  }

  template <typename T>
  std::function<void(const YAML::Node&)> value(T& out) {
    return [this, &out](const YAML::Node& node) {
      try {
        out = node.as<T>();
      } catch (const YAML::Exception&) {
        fail(node, where_ + ": \"" + (node.IsScalar() ? node.Scalar() : std::string("…")) +
                       "\" is not " + kind<T>());
      }
    };
  }

  const std::string& where() const { return where_; }

 private:
  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  template <typename T>
  static const char* kind() {
    if constexpr (std::is_same_v<T, bool>) return "true or false";
    if constexpr (std::is_integral_v<T>) return "an integer";
    if constexpr (std::is_floating_point_v<T>) return "a number";
    return "text";
  }

  std::string file_;
  std::string where_;
};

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

void read_root(Reader& r, const YAML::Node& root, RigConfig& c) {
  std::vector<Field> gpio = {
      {"consumer", r.value(c.gpio.consumer)},
      {"backend", [&r, &c](const YAML::Node& n) {
         const std::string backend = n.as<std::string>();
         if (backend != "libgpiod" && backend != "fake")
           r.fail(n, "gpio.backend: \"" + backend + "\" is not libgpiod or fake");
         c.gpio_fake = backend == "fake";
       }}};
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
            {{"rig",
              [&r, &c](const YAML::Node& n) {
                const std::string rig = n.as<std::string>();
                if (rig != "sim" && rig != "hardware")
                  r.fail(n, "rig: \"" + rig + "\" is not sim or hardware");
                c.simulated = rig == "sim";
              }},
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
                              r.section(v, "cameras.thermal_mapping",
                                        {{"mode",
                                          [&r, &m](const YAML::Node& mode) {
                                            const std::string text = mode.as<std::string>();
                                            if (text != "fixed" && text != "automatic")
                                              r.fail(mode, "cameras.thermal_mapping.mode: \"" +
                                                               text +
                                                               "\" is not fixed or automatic");
                                            m.mode = text == "fixed"
                                                         ? drivers::ThermalMapping::Mode::fixed
                                                         : drivers::ThermalMapping::Mode::automatic;
                                          }},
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
             {"sim", [&](const YAML::Node& n) {
                r.section(n, "sim",
                          {{"width", r.value(c.sim.width)},
                           {"height", r.value(c.sim.height)},
                           {"seed", r.value(c.sim.seed)},
                           {"pairs_folder", r.value(c.sim.pairs_folder)},
                           {"start_angle_deg", r.value(c.sim.start_angle_deg)},
                           {"hfov_deg", r.value(c.sim.hfov_deg)},
                           {"misalign_x_px", r.value(c.sim.misalign_x_px)},
                           {"misalign_y_px", r.value(c.sim.misalign_y_px)},
                           {"dropout_probability", r.value(c.sim.dropout_probability)}});
              }}});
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
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot read the configuration");
  std::stringstream text;
  text << in.rdbuf();
  RigConfig config = default_rig_config();
  config.text = text.str();
  YAML::Node root;
  try {
    root = YAML::Load(config.text);
  } catch (const YAML::ParserException& e) {
    throw std::runtime_error(file.string() + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (root.IsNull()) return config;  // an empty file: every default
  Reader reader(file.string());
  read_root(reader, root, config);
  return config;
}

}  // namespace rgbt::app
