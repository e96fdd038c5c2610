// `--console ADDR:PORT` read into the console's settings.
#include "app/console/console_settings.h"

#include <charconv>
#include <stdexcept>

#include "app/input_limits.h"

namespace rgbt::app {

void parse_console_listen(const std::string& text, ConsoleSettings& settings) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0)
    throw std::invalid_argument("--console: \"" + text + "\" is not ADDR:PORT (127.0.0.1:8080)");
  const std::string port = text.substr(colon + 1);
  int value = 0;
  const auto [end, error] = std::from_chars(port.data(), port.data() + port.size(), value);
  if (error != std::errc{} || end != port.data() + port.size() || port.empty())
    throw std::invalid_argument("--console: \"" + port + "\" in \"" + text +
                                "\" is not a port number");
  if (!console_port.holds(value))
    throw std::invalid_argument("--console: port " + port + " is outside [0, 65535]");
  settings.address = text.substr(0, colon);
  settings.port = value == 0 ? ConsoleSettings::any_free_port : value;
}

}  // namespace rgbt::app
