// Names of the turntable's GPIO lines.
#include "drivers/gpio/gpio_lines.h"

namespace rgbt::drivers {

bool is_output(GpioLine line) {
  return line == GpioLine::step || line == GpioLine::dir || line == GpioLine::enable;
}

std::string_view to_string(GpioLine line) {
  switch (line) {
    case GpioLine::step:
      return "STEP";
    case GpioLine::dir:
      return "DIR";
    case GpioLine::enable:
      return "ENABLE";
    case GpioLine::limit_ccw:
      return "LIMIT_CCW";
    case GpioLine::limit_cw:
      return "LIMIT_CW";
    case GpioLine::home:
      return "HOME";
    case GpioLine::estop:
      return "ESTOP";
  }
  return "?";
}

std::optional<GpioLine> gpio_line_named(std::string_view name) {
  for (const GpioLine line : all_gpio_lines) {
    if (to_string(line) == name) return line;
  }
  return std::nullopt;
}

std::string describe_wiring(GpioLine line, const GpioLineConfig& wiring) {
  return "GPIO " + std::string(to_string(line)) + " (" +
         (wiring.name.empty() ? wiring.chip + " line " + std::to_string(wiring.offset)
                              : "\"" + wiring.name + "\"") +
         ")";
}

}  // namespace rgbt::drivers
