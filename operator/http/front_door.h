// The operator's rooms' front door: the one socket their port listens on. It reads every
// request's head itself, gives a connection that has shown no valid token a deadline for each
// request and a cap on its kind (the one heard from least gives way), answers the urgent calls
// (the e-stop) on its own thread ahead of everything, and relays every other request to the HTTP
// server behind it on the loopback. So nothing an unauthenticated peer sends, or holds open,
// delays a stop.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

namespace rgbt::op {

struct DoorLimits {
  std::size_t unauthenticated = 32;   // without a valid token; the one heard from least gives way
  std::size_t connections = 256;      // all of them; beyond, a new one is closed at once
  std::int64_t request_ms = 2000;     // an unauthenticated request, from its first byte to its end
  std::int64_t idle_ms = 5000;        // an unauthenticated connection with nothing in flight
  std::size_t head_bytes = 8192;      // a request's line and headers
  std::size_t strangers_relayed = 4;  // strangers' requests at the server at once; beyond, 503
};

// What the door reads of a request's head.
struct RequestHead {
  std::string_view method;
  std::string_view path;         // the target before any '?'
  std::string_view query_token;  // the query's `token`, as sent
  std::string_view bearer;       // "Authorization: Bearer …"
  std::size_t content_length = 0;
  bool chunked = false;  // a body the door does not relay (none of the rooms' clients sends one)
};

// The head's fields, from its request line to the blank line that ends it; false when it is not
// an HTTP/1 request head. Views into `head`.
bool parse_request_head(std::string_view head, RequestHead& parsed);

// An answer the door gives itself: its status and JSON body.
struct DoorAnswer {
  int status = 200;
  std::string json;
};

class FrontDoor {
 public:
  using Urgent = std::function<DoorAnswer()>;
  // Whether a head carries the rooms' token: an urgent call must carry it in Authorization.
  using Authentic = std::function<bool(const RequestHead& head)>;

  // Binds `address`:`port` (0: any free port); throws std::runtime_error naming where.
  FrontDoor(const std::string& address, int port, DoorLimits limits = {});
  ~FrontDoor();
  FrontDoor(const FrontDoor&) = delete;
  FrontDoor& operator=(const FrontDoor&) = delete;

  int port() const { return port_; }
  // Before open(): a POST at `path` the door answers on its own thread, with the token in
  // Authorization (else 401 `unauthorised`), and never relays.
  void urgent(std::string path, Urgent act, std::string unauthorised);
  // Starts its thread, which runs `thread_setup` first, relaying to 127.0.0.1:`upstream_port`.
  void open(int upstream_port, Authentic authentic, std::function<void()> thread_setup);
  // Stops taking connections and closes those open.
  void close();

  // Connections open now, and those without a valid token; for the tests and the benchmark.
  std::size_t open_connections() const { return open_.load(std::memory_order_relaxed); }
  std::size_t unauthenticated_connections() const {
    return unauthenticated_.load(std::memory_order_relaxed);
  }

 private:
  struct Link;
  struct Route {
    std::string path;
    Urgent act;
    std::string unauthorised;
  };

  void run();
  void accept_all(std::int64_t now_ns);
  void pump(Link& link, std::int64_t now_ns);
  bool read_client(Link& link, std::int64_t now_ns);
  bool take_head(Link& link, std::int64_t now_ns);
  void take_body(Link& link, std::int64_t now_ns);
  bool relay_upstream(Link& link, std::int64_t now_ns);
  void answer(Link& link, const DoorAnswer& answer);
  bool connect_upstream(Link& link);
  void drop_upstream(Link& link);
  void watch(Link& link);
  void interest(int fd, std::uint32_t& current, std::uint32_t wanted, std::uint64_t tag);
  std::size_t strangers_relayed() const;
  void shut(Link& link);
  void sweep(std::int64_t now_ns);
  Link* quietest_stranger(const Link* spared);

  DoorLimits limits_;
  int listener_ = -1;
  std::uint32_t listener_events_ = 0;
  std::int64_t listener_rests_until_ns_ = 0;  // out of descriptors: accepting again after it
  int port_ = 0;
  int epoll_ = -1;
  int wake_ = -1;  // an eventfd: close() wakes the thread with it
  int upstream_port_ = 0;
  Authentic authentic_;
  std::vector<Route> urgent_;
  std::vector<std::unique_ptr<Link>> links_;
  std::atomic<std::size_t> open_{0};
  std::atomic<std::size_t> unauthenticated_{0};
  std::atomic<bool> closing_{false};
  std::thread thread_;
};

}  // namespace rgbt::op
