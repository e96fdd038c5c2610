// Telling systemd the service is ready and alive (sd_notify's protocol: a datagram to
// $NOTIFY_SOCKET), pinging WATCHDOG=1 at half of WatchdogSec. Outside systemd it does nothing.
#pragma once

#include <cstdint>
#include <string>

namespace rgbt::rt {

class SystemdNotifier {
 public:
  SystemdNotifier();  // reads NOTIFY_SOCKET and WATCHDOG_USEC
  bool active() const { return !socket_path_.empty(); }
  std::int64_t watchdog_interval_ns() const { return watchdog_ns_; }
  void ready();
  void status(const std::string& text);
  // Pings when half the watchdog interval has passed since the last ping.
  void keep_alive(std::int64_t now_ns);
  void stopping();

 private:
  void send(const std::string& message);

  std::string socket_path_;
  std::int64_t watchdog_ns_ = 0;
  std::int64_t last_ping_ns_ = 0;
};

}  // namespace rgbt::rt
