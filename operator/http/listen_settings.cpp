// `--console ADDR:PORT` read into a room's listening settings, and its threads set up.
#include "operator/http/listen_settings.h"

#include <arpa/inet.h>
#include <pthread.h>

#include <charconv>
#include <cstdio>
#include <stdexcept>

#include "rt/rt_setup.h"

namespace rgbt::op {

void parse_listen(const std::string& text, ListenSettings& settings, const std::string& option) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0)
    throw std::invalid_argument(option + ": \"" + text + "\" is not ADDR:PORT (127.0.0.1:8080)");
  const std::string port = text.substr(colon + 1);
  int value = 0;
  const auto [end, error] = std::from_chars(port.data(), port.data() + port.size(), value);
  if (error != std::errc{} || end != port.data() + port.size() || port.empty())
    throw std::invalid_argument(option + ": \"" + port + "\" in \"" + text +
                                "\" is not a port number");
  if (!listen_port.holds(value))
    throw std::invalid_argument(option + ": port " + port + " is outside [0, 65535]");
  settings.address = text.substr(0, colon);
  if (settings.address.size() > 2 && settings.address.front() == '[' &&
      settings.address.back() == ']')  // an IPv6 address, as a URL writes it
    settings.address = settings.address.substr(1, settings.address.size() - 2);
  if (!listenable_address(settings.address))
    throw std::invalid_argument(option + ": \"" + settings.address + "\" in \"" + text +
                                "\" is not an IPv4 or IPv6 address");
  settings.port = value == 0 ? ListenSettings::any_free_port : value;
}

bool listenable_address(const std::string& address) {
  unsigned char bytes[sizeof(in6_addr)];
  return address == "localhost" || inet_pton(AF_INET, address.c_str(), bytes) == 1 ||
         inet_pton(AF_INET6, address.c_str(), bytes) == 1;
}

void operator_thread_setup(const ListenSettings& settings, const char* role, int nice) {
  const std::string name = std::string("console-") + role;
  rt::RtRequest give_way;
  give_way.nice = nice;
  give_way.cpu = settings.cpu;
  for (const std::string& warning : rt::apply_rt(give_way))
    std::fprintf(stderr, "warning: %s thread: %s\n", name.c_str(), warning.c_str());
  // Named last: a thread that shows the name is set up.
  pthread_setname_np(pthread_self(), name.substr(0, 15).c_str());  // the kernel keeps 15 bytes
}

}  // namespace rgbt::op
