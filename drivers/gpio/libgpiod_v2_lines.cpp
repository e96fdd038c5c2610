// LibgpiodLines on the libgpiod 2 API, built instead of the 1.6 flavour when pkg-config reports
// libgpiod >= 2 (Debian 12 ships 1.6.3, so this file is not compiled on the reference machine).
#include <gpiod.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "drivers/gpio/libgpiod_lines.h"

namespace rgbt::drivers {

struct LibgpiodLines::Handle {
  gpiod_chip* chip = nullptr;
  gpiod_line_request* request = nullptr;
  unsigned offset = 0;
};

namespace {

// "gpiochip0", "0" and "/dev/gpiochip0" all name the same chip.
std::string chip_path(const std::string& chip) {
  if (chip.rfind("/dev/", 0) == 0) return chip;
  if (!chip.empty() && chip.find_first_not_of("0123456789") == std::string::npos)
    return "/dev/gpiochip" + chip;
  return "/dev/" + chip;
}

void find_by_name(GpioLine which, const GpioLineConfig& c, gpiod_chip*& chip, unsigned& offset) {
  for (const auto& entry : std::filesystem::directory_iterator("/dev")) {
    if (entry.path().filename().string().rfind("gpiochip", 0) != 0) continue;
    gpiod_chip* candidate = gpiod_chip_open(entry.path().c_str());
    if (candidate == nullptr) continue;
    const int found = gpiod_chip_get_line_offset_from_name(candidate, c.name.c_str());
    if (found >= 0) {
      chip = candidate;
      offset = static_cast<unsigned>(found);
      return;
    }
    gpiod_chip_close(candidate);
  }
  throw std::runtime_error(describe_wiring(which, c) + ": no line of that name");
}

}  // namespace

LibgpiodLines::LibgpiodLines(const GpioConfig& config) {
  try {
    for (const GpioLine which : all_gpio_lines) {
      const GpioLineConfig& c = config[which];
      if (!c.used()) continue;
      auto* handle = new Handle;
      handles_[static_cast<std::size_t>(which)] = handle;
      if (!c.name.empty()) {
        find_by_name(which, c, handle->chip, handle->offset);
      } else {
        handle->chip = gpiod_chip_open(chip_path(c.chip).c_str());
        if (handle->chip == nullptr)
          throw std::runtime_error(describe_wiring(which, c) +
                                   ": cannot open the chip: " + std::strerror(errno));
        handle->offset = static_cast<unsigned>(c.offset);
      }
      gpiod_line_settings* settings = gpiod_line_settings_new();
      gpiod_line_settings_set_direction(
          settings, is_output(which) ? GPIOD_LINE_DIRECTION_OUTPUT : GPIOD_LINE_DIRECTION_INPUT);
      gpiod_line_settings_set_active_low(settings, c.active_low);
      if (is_output(which))
        gpiod_line_settings_set_output_value(settings, GPIOD_LINE_VALUE_INACTIVE);
      gpiod_line_config* lines = gpiod_line_config_new();
      gpiod_line_config_add_line_settings(lines, &handle->offset, 1, settings);
      gpiod_request_config* request = gpiod_request_config_new();
      gpiod_request_config_set_consumer(request, config.consumer.c_str());
      handle->request = gpiod_chip_request_lines(handle->chip, request, lines);
      const int error = errno;
      gpiod_request_config_free(request);
      gpiod_line_config_free(lines);
      gpiod_line_settings_free(settings);
      if (handle->request == nullptr)
        throw std::runtime_error(describe_wiring(which, c) +
                                 ": cannot request it: " + std::strerror(error));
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
    if (handle->request != nullptr) gpiod_line_request_release(handle->request);
    if (handle->chip != nullptr) gpiod_chip_close(handle->chip);
    delete handle;
    handle = nullptr;
  }
}

void LibgpiodLines::set(GpioLine output, bool asserted) {
  Handle* handle = handles_[static_cast<std::size_t>(output)];
  if (handle == nullptr || handle->request == nullptr) return;
  if (gpiod_line_request_set_value(
          handle->request, handle->offset,
          asserted ? GPIOD_LINE_VALUE_ACTIVE : GPIOD_LINE_VALUE_INACTIVE) != 0)
    throw std::runtime_error("GPIO " + std::string(to_string(output)) +
                             ": cannot set: " + std::strerror(errno));
}

bool LibgpiodLines::get(GpioLine input) {
  Handle* handle = handles_[static_cast<std::size_t>(input)];
  if (handle == nullptr || handle->request == nullptr) return false;
  const gpiod_line_value value = gpiod_line_request_get_value(handle->request, handle->offset);
  if (value == GPIOD_LINE_VALUE_ERROR)
    throw std::runtime_error("GPIO " + std::string(to_string(input)) +
                             ": cannot read: " + std::strerror(errno));
  return value == GPIOD_LINE_VALUE_ACTIVE;
}

void LibgpiodLines::make_safe() {
  for (const GpioLine output : {GpioLine::enable, GpioLine::step}) {
    Handle* handle = handles_[static_cast<std::size_t>(output)];
    if (handle != nullptr && handle->request != nullptr)
      gpiod_line_request_set_value(handle->request, handle->offset, GPIOD_LINE_VALUE_INACTIVE);
  }
}

}  // namespace rgbt::drivers
