// GPIO lines through libgpiod (the character device /dev/gpiochipN), v1.6 or v2 API.
#pragma once

#include <array>

#include "drivers/gpio/gpio_lines.h"

namespace rgbt::drivers {

class LibgpiodLines final : public GpioLines {
 public:
  // Requests every wired line: outputs start at their safe level (ENABLE off, STEP and DIR low),
  // inputs as inputs. Throws std::runtime_error naming the line and chip that cannot be found or
  // is held by another program.
  explicit LibgpiodLines(const GpioConfig& config);
  // Leaves the outputs safe and releases the lines. The kernel then lets them revert, which is
  // why ENABLE needs a hardware pull to "disabled" (docs/rig.md).
  ~LibgpiodLines() override;
  LibgpiodLines(const LibgpiodLines&) = delete;
  LibgpiodLines& operator=(const LibgpiodLines&) = delete;

  void set(GpioLine output, bool asserted) override;
  bool get(GpioLine input) override;
  void make_safe() override;

 private:
  struct Handle;  // the API flavour's line request
  void release_all();

  std::array<Handle*, gpio_line_count> handles_{};
};

}  // namespace rgbt::drivers
