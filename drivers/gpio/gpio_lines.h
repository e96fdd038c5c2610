// The GPIO seam: the turntable's output lines (STEP, DIR, ENABLE) and input lines (limit
// switches, home switch, e-stop), by logical level, with a libgpiod and a file-backed backend.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace rgbt::drivers {

enum class GpioLine { step, dir, enable, limit_ccw, limit_cw, home, estop };
inline constexpr std::size_t gpio_line_count = 7;
inline constexpr std::array<GpioLine, gpio_line_count> all_gpio_lines = {
    GpioLine::step,     GpioLine::dir,  GpioLine::enable, GpioLine::limit_ccw,
    GpioLine::limit_cw, GpioLine::home, GpioLine::estop};

bool is_output(GpioLine line);
// "STEP", "DIR", "ENABLE", "LIMIT_CCW", "LIMIT_CW", "HOME", "ESTOP".
std::string_view to_string(GpioLine line);
std::optional<GpioLine> gpio_line_named(std::string_view name);

// Where one line is wired: a chip and offset, or a line name looked up over every chip.
struct GpioLineConfig {
  std::string chip;  // "gpiochip0", "/dev/gpiochip0", a chip label, or its number
  int offset = -1;
  std::string name;         // the line's name in the device tree, instead of chip + offset
  bool active_low = false;  // asserted is electrically low
  bool used() const { return offset >= 0 || !name.empty(); }
};

// "GPIO STEP (gpiochip0 line 17)" or "GPIO ESTOP ("ESTOP")": how errors name a line.
std::string describe_wiring(GpioLine line, const GpioLineConfig& wiring);

struct GpioConfig {
  std::array<GpioLineConfig, gpio_line_count> lines;
  std::string consumer = "rgbt-rig";  // how the kernel names the lines' holder
  GpioLineConfig& operator[](GpioLine line) { return lines[static_cast<std::size_t>(line)]; }
  const GpioLineConfig& operator[](GpioLine line) const {
    return lines[static_cast<std::size_t>(line)];
  }
};

// Levels are logical: `true` is asserted (STEP high, DIR clockwise, ENABLE on, a switch
// closed), whatever the wiring's polarity.
class GpioLines {
 public:
  virtual ~GpioLines() = default;
  virtual void set(GpioLine output, bool asserted) = 0;
  // An input that is not wired reads as not asserted.
  virtual bool get(GpioLine input) = 0;
  // ENABLE off and STEP low: the state the turntable is left in on a fault or on exit.
  virtual void make_safe() = 0;
};

}  // namespace rgbt::drivers
