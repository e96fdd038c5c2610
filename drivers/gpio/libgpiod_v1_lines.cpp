// LibgpiodLines on the libgpiod 1.6 API that Debian 12 ships.
#include <gpiod.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

#include "drivers/gpio/libgpiod_lines.h"

namespace rgbt::drivers {

struct LibgpiodLines::Handle {
  gpiod_chip* chip = nullptr;
  gpiod_line* line = nullptr;
};

namespace {

void find(GpioLine which, const GpioLineConfig& c, gpiod_chip*& chip, gpiod_line*& line) {
  if (!c.name.empty()) {
    line = gpiod_line_find(c.name.c_str());
    if (line == nullptr)
      throw std::runtime_error(describe_wiring(which, c) + ": no line of that name");
    chip = gpiod_line_get_chip(line);
    return;
  }
  chip = gpiod_chip_open_lookup(c.chip.c_str());
  if (chip == nullptr)
    throw std::runtime_error(describe_wiring(which, c) +
                             ": cannot open the chip: " + std::strerror(errno));
  line = gpiod_chip_get_line(chip, static_cast<unsigned>(c.offset));
  if (line == nullptr) {
    gpiod_chip_close(chip);
    throw std::runtime_error(describe_wiring(which, c) + ": the chip has no such line");
  }
}

}  // namespace

LibgpiodLines::LibgpiodLines(const GpioConfig& config) {
  try {
    for (const GpioLine which : all_gpio_lines) {
      const GpioLineConfig& c = config[which];
      if (!c.used()) continue;
      auto* handle = new Handle;
      handles_[static_cast<std::size_t>(which)] = handle;
      find(which, c, handle->chip, handle->line);
      const int flags = c.active_low ? GPIOD_LINE_REQUEST_FLAG_ACTIVE_LOW : 0;
      const int status =
          is_output(which)
              ? gpiod_line_request_output_flags(handle->line, config.consumer.c_str(), flags, 0)
              : gpiod_line_request_input_flags(handle->line, config.consumer.c_str(), flags);
      if (status != 0) {
        const char* holder = gpiod_line_consumer(handle->line);
        handle->line = nullptr;  // not ours to release
        throw std::runtime_error(
            describe_wiring(which, c) + ": cannot request it: " + std::strerror(errno) +
            (holder != nullptr ? std::string(" (held by \"") + holder + "\")" : std::string()));
      }
    }
  } catch (...) {
    release_all();
    throw;
  }
}

LibgpiodLines::~LibgpiodLines() { release_all(); }

void LibgpiodLines::release_all() {
  make_safe();
  for (Handle*& handle : handles_) {
    if (handle == nullptr) continue;
    if (handle->line != nullptr) gpiod_line_release(handle->line);
    if (handle->chip != nullptr) gpiod_chip_close(handle->chip);
    delete handle;
    handle = nullptr;
  }
}

void LibgpiodLines::set(GpioLine output, bool asserted) {
  Handle* handle = handles_[static_cast<std::size_t>(output)];
  if (handle == nullptr || handle->line == nullptr) return;
  if (gpiod_line_set_value(handle->line, asserted ? 1 : 0) != 0)
    throw std::runtime_error("GPIO " + std::string(to_string(output)) +
                             ": cannot set: " + std::strerror(errno));
}

bool LibgpiodLines::get(GpioLine input) {
  Handle* handle = handles_[static_cast<std::size_t>(input)];
  if (handle == nullptr || handle->line == nullptr) return false;
  const int value = gpiod_line_get_value(handle->line);
  if (value < 0)
    throw std::runtime_error("GPIO " + std::string(to_string(input)) +
                             ": cannot read: " + std::strerror(errno));
  return value == 1;
}

void LibgpiodLines::make_safe() {
  for (const GpioLine output : {GpioLine::enable, GpioLine::step}) {
    Handle* handle = handles_[static_cast<std::size_t>(output)];
    if (handle != nullptr && handle->line != nullptr) gpiod_line_set_value(handle->line, 0);
  }
}

}  // namespace rgbt::drivers
