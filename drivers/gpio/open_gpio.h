// The GPIO lines' front door: the turntable's lines as the configuration wires them, through
// libgpiod, with the backend behind it.
#pragma once

#include <memory>

#include "drivers/gpio/gpio_lines.h"

namespace rgbt::drivers {

// Every wired line requested on its chip (libgpiod 1.6, or 2 when present); throws
// std::runtime_error naming the line and chip that cannot be found or is held by another program.
std::unique_ptr<GpioLines> open_gpio(const GpioConfig& config);

}  // namespace rgbt::drivers
