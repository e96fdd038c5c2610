// The turntable's lines through libgpiod.
#include "drivers/gpio/open_gpio.h"

#include "drivers/gpio/libgpiod_lines.h"

namespace rgbt::drivers {

std::unique_ptr<GpioLines> open_gpio(const GpioConfig& config) {
  return std::make_unique<LibgpiodLines>(config);
}

}  // namespace rgbt::drivers
