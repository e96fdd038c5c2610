// The sd_notify datagram, written here so the rig needs no libsystemd.
#include "rt/systemd_notify.h"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstddef>
#include <cstdlib>
#include <cstring>

namespace rgbt::rt {

SystemdNotifier::SystemdNotifier() {
  if (const char* path = std::getenv("NOTIFY_SOCKET")) socket_path_ = path;
  if (const char* usec = std::getenv("WATCHDOG_USEC")) watchdog_ns_ = std::atoll(usec) * 1000;
}

void SystemdNotifier::send(const std::string& message) {
  if (socket_path_.empty() || socket_path_.size() >= sizeof(sockaddr_un::sun_path)) return;
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return;
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::memcpy(address.sun_path, socket_path_.data(), socket_path_.size());
  if (address.sun_path[0] == '@') address.sun_path[0] = '\0';  // an abstract socket
  const auto length = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + socket_path_.size());
  ::sendto(fd, message.data(), message.size(), MSG_NOSIGNAL, reinterpret_cast<sockaddr*>(&address),
           length);
  ::close(fd);
}

void SystemdNotifier::ready() { send("READY=1"); }
void SystemdNotifier::status(const std::string& text) { send("STATUS=" + text); }
void SystemdNotifier::stopping() { send("STOPPING=1"); }

void SystemdNotifier::keep_alive(std::int64_t now_ns) {
  if (watchdog_ns_ <= 0 || now_ns - last_ping_ns_ < watchdog_ns_ / 2) return;
  last_ping_ns_ = now_ns;
  send("WATCHDOG=1");
}

}  // namespace rgbt::rt
