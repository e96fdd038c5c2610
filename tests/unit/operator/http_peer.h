// A raw TCP connection to an operator's room, as a browser or a stranger opens it, and the
// requests and answers the room's tests write and read through it.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <string>

#include "rt/monotonic_clock.h"

namespace rgbt::op {

using namespace std::chrono_literals;

// One TCP connection to the door, as a browser or a stranger opens it.
class Peer {
 public:
  explicit Peer(int port) : fd_(::socket(AF_INET, SOCK_STREAM, 0)) {
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(static_cast<std::uint16_t>(port));
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = ::connect(fd_, reinterpret_cast<const sockaddr*>(&to), sizeof to) == 0;
  }
  ~Peer() { ::close(fd_); }
  Peer(const Peer&) = delete;
  Peer& operator=(const Peer&) = delete;

  bool connected() const { return connected_; }
  // Shuts the sending side, as `nc -N` does after its request: the answer must still come.
  void done_sending() { ::shutdown(fd_, SHUT_WR); }
  bool send(const std::string& bytes) {
    return ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL) ==
           static_cast<ssize_t>(bytes.size());
  }
  // The next answer, whole (its body `Content-Length` long), or what came within `wait`.
  std::string answer(std::chrono::milliseconds wait = 2000ms) {
    const std::int64_t until = rt::monotonic_ns() + wait.count() * 1'000'000;
    while (rt::monotonic_ns() < until && whole(received_) == 0) {
      pollfd ready{fd_, POLLIN, 0};
      if (::poll(&ready, 1, 20) != 1) continue;
      char bytes[4096];
      const ssize_t n = ::recv(fd_, bytes, sizeof bytes, 0);
      if (n <= 0) break;
      received_.append(bytes, static_cast<std::size_t>(n));
    }
    const std::size_t n = whole(received_) > 0 ? whole(received_) : received_.size();
    const std::string got = received_.substr(0, n);
    received_.erase(0, n);
    return got;
  }
  // Whether the room closes this connection within `wait` (0: already).
  bool closed_within(std::chrono::milliseconds wait) {
    const std::int64_t until = rt::monotonic_ns() + wait.count() * 1'000'000;
    do {
      pollfd ready{fd_, POLLIN, 0};
      if (::poll(&ready, 1, wait.count() > 0 ? 20 : 0) != 1) continue;
      char byte;
      return ::recv(fd_, &byte, 1, MSG_PEEK) <= 0;  // else it answered instead
    } while (rt::monotonic_ns() < until);
    return false;
  }

 private:
  // The length of the first whole answer in `got`; 0 while it is not all there.
  static std::size_t whole(const std::string& got) {
    const std::size_t head_end = got.find("\r\n\r\n");
    if (head_end == std::string::npos) return 0;
    const std::size_t length = got.find("Content-Length: ");
    const std::size_t body =
        length == std::string::npos || length > head_end ? 0 : std::stoul(got.substr(length + 16));
    return got.size() >= head_end + 4 + body ? head_end + 4 + body : 0;
  }

  int fd_;
  bool connected_ = false;
  std::string received_;
};

inline std::string request(const std::string& line, const std::string& with_token = "",
                           const std::string& body = "") {
  std::string head = line + " HTTP/1.1\r\nHost: 127.0.0.1\r\n";
  if (!with_token.empty()) head += "Authorization: Bearer " + with_token + "\r\n";
  if (!body.empty()) head += "Content-Type: application/json\r\n";
  return head + "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
}

// An answer's status; -1 when what came is not one.
inline int status_in(const std::string& answer) {
  return answer.rfind("HTTP/1.1 ", 0) == 0 ? std::stoi(answer.substr(9, 3)) : -1;
}

}  // namespace rgbt::op
