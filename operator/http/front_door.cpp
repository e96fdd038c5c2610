// The front door's one thread: accept, read each request's head, answer the urgent calls, relay
// the rest both ways through fixed buffers, and close what overstays its deadline.
#include "operator/http/front_door.h"

#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <stdexcept>

#include "rt/monotonic_clock.h"

namespace rgbt::op {
namespace {

constexpr std::size_t to_upstream_bytes = 16 * 1024;  // a head and the largest body (4 KiB)
constexpr std::size_t to_client_bytes = 64 * 1024;    // a view's JPEG in a few turns
constexpr std::uint64_t listener_tag = ~std::uint64_t{0};
constexpr std::uint64_t wake_tag = listener_tag - 1;
constexpr std::int64_t ms = 1'000'000;
constexpr std::string_view close_header = "Connection: close\r\n";

bool same_text_ignoring_case(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return (x | 0x20) == (y | 0x20);
         });
}

// RFC 9110's tchar: what a header's name is made of.
bool is_token_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 ||
         std::string_view("!#$%&'*+-.^_`|~").find(c) != std::string_view::npos;
}

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r'))
    s.remove_suffix(1);
  return s;
}

// The query's `token=` value, as sent (the rooms' tokens are hex: nothing to decode).
std::string_view token_in(std::string_view query) {
  while (!query.empty()) {
    const std::size_t amp = query.find('&');
    const std::string_view pair = query.substr(0, amp);
    if (pair.rfind("token=", 0) == 0) return pair.substr(6);
    if (amp == std::string_view::npos) break;
    query.remove_prefix(amp + 1);
  }
  return {};
}

const char* reason_of(int status) {
  switch (status) {
    case 200:
      return "OK";
    case 400:
      return "Bad Request";
    case 401:
      return "Unauthorized";
    case 409:
      return "Conflict";
    case 431:
      return "Request Header Fields Too Large";
    case 501:
      return "Not Implemented";
    case 502:
      return "Bad Gateway";
    case 503:
      return "Service Unavailable";
    default:
      return "Status";
  }
}

epoll_event event_of(std::uint32_t events, std::uint64_t tag) {
  epoll_event event{};
  event.events = events;
  event.data.u64 = tag;
  return event;
}

void set_nodelay(int fd) {
  const int on = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &on, sizeof on);
}

}  // namespace

bool parse_request_head(std::string_view head, RequestHead& parsed) {
  parsed = {};
  const std::size_t line_end = head.find("\r\n");
  if (line_end == std::string_view::npos) return false;
  const std::string_view line = head.substr(0, line_end);
  const std::size_t sp1 = line.find(' ');
  const std::size_t sp2 = line.rfind(' ');
  if (sp1 == std::string_view::npos || sp2 <= sp1 || line.substr(sp2 + 1).rfind("HTTP/1.", 0) != 0)
    return false;
  parsed.method = line.substr(0, sp1);
  const std::string_view target = line.substr(sp1 + 1, sp2 - sp1 - 1);
  const std::size_t question = target.find('?');
  parsed.path = target.substr(0, question);
  if (question != std::string_view::npos)
    parsed.query_token = token_in(target.substr(question + 1));
  std::string_view rest = head.substr(line_end + 2);
  bool has_length = false;
  while (!rest.empty() && rest.rfind("\r\n", 0) != 0) {
    const std::size_t end = rest.find("\r\n");
    const std::string_view field = rest.substr(0, end);
    rest.remove_prefix(end == std::string_view::npos ? rest.size() : end + 2);
    const std::size_t colon = field.find(':');
    if (colon == std::string_view::npos || colon == 0) return false;
    const std::string_view name = field.substr(0, colon);
    // A name of token characters only, and one length: the server behind must read the request
    // as the door does, or a body could carry a request the door never saw.
    if (!std::all_of(name.begin(), name.end(), is_token_char)) return false;
    const std::string_view value = trimmed(field.substr(colon + 1));
    if (same_text_ignoring_case(name, "Content-Length")) {
      if (has_length) return false;
      has_length = true;
      const auto [end_of_number, error] =
          std::from_chars(value.data(), value.data() + value.size(), parsed.content_length);
      if (error != std::errc() || end_of_number != value.data() + value.size()) return false;
    } else if (same_text_ignoring_case(name, "Transfer-Encoding")) {
      parsed.chunked = true;
    } else if (same_text_ignoring_case(name, "Authorization") && value.rfind("Bearer ", 0) == 0) {
      parsed.bearer = value.substr(7);
    }
  }
  return true;
}

// Bytes waiting to go one way, in fixed storage: [begin, end) of `bytes`.
struct Buffer {
  std::vector<char> bytes;
  std::size_t begin = 0;
  std::size_t end = 0;
  std::size_t pending() const { return end - begin; }
  std::size_t room() {
    if (begin == end) begin = end = 0;
    return bytes.size() - end;
  }
  void append(const char* data, std::size_t n) {
    if (bytes.size() - end < n) {  // compact first
      std::memmove(bytes.data(), bytes.data() + begin, pending());
      end -= begin;
      begin = 0;
    }
    std::memcpy(bytes.data() + end, data, n);
    end += n;
  }
};

struct FrontDoor::Link {
  std::size_t slot = 0;
  bool in_use = false;
  int client = -1;
  int upstream = -1;
  bool connecting = false;
  bool authenticated = false;
  bool closing = false;  // answered, or its server went: what is pending goes, then it closes
  bool in_body = false;
  bool awaiting_body = false;  // a stranger's whole head, read on until its body is all there too
  // The client shut its sending side: the answers to what it sent still go. The server is not
  // told (cpp-httplib takes a half-closed peer for gone and would not answer); it closes the
  // connection at its keep-alive timeout, and the door the client's with it.
  bool client_done = false;
  std::uint32_t client_events = 0;  // the interest registered for each side; 0: not registered
  std::uint32_t upstream_events = 0;
  std::size_t body_left = 0;
  std::int64_t heard_ns = 0;          // when the client last sent bytes, or connected
  std::int64_t request_from_ns = -1;  // the first byte of the request under way; -1: none
  std::int64_t active_ns = 0;         // a request relayed or answer bytes delivered
  std::vector<char> head;
  std::size_t head_len = 0;
  Buffer to_upstream;
  Buffer to_client;

  bool has_whole_head() const {
    return std::string_view(head.data(), head_len).find("\r\n\r\n") != std::string_view::npos;
  }
};

FrontDoor::FrontDoor(const std::string& address, int port, DoorLimits limits) : limits_(limits) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  addrinfo* found = nullptr;
  const std::string service = std::to_string(port);
  if (::getaddrinfo(address.c_str(), service.c_str(), &hints, &found) != 0 || found == nullptr)
    throw std::runtime_error("not an address of this machine");
  std::string why = "in use, or not an address of this machine";
  for (const addrinfo* a = found; a != nullptr && listener_ < 0; a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
    if (fd < 0) continue;
    const int on = 1;
    ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &on, sizeof on);
    if (::bind(fd, a->ai_addr, a->ai_addrlen) == 0 && ::listen(fd, 128) == 0) {
      listener_ = fd;
    } else {
      why = std::strerror(errno);
      ::close(fd);
    }
  }
  ::freeaddrinfo(found);
  if (listener_ < 0) throw std::runtime_error(why);
  sockaddr_storage bound{};
  socklen_t size = sizeof bound;
  ::getsockname(listener_, reinterpret_cast<sockaddr*>(&bound), &size);
  port_ = ntohs(bound.ss_family == AF_INET6 ? reinterpret_cast<sockaddr_in6*>(&bound)->sin6_port
                                            : reinterpret_cast<sockaddr_in*>(&bound)->sin_port);
  for (std::size_t k = 0; k < limits_.connections; ++k) {
    links_.push_back(std::make_unique<Link>());
    links_.back()->slot = k;
  }
}

FrontDoor::~FrontDoor() {
  close();
  if (listener_ >= 0) ::close(listener_);
}

void FrontDoor::urgent(std::string path, Urgent act, std::string unauthorised) {
  urgent_.push_back({std::move(path), std::move(act), std::move(unauthorised)});
}

void FrontDoor::open(int upstream_port, Authentic authentic, std::function<void()> thread_setup) {
  upstream_port_ = upstream_port;
  authentic_ = std::move(authentic);
  epoll_ = ::epoll_create1(EPOLL_CLOEXEC);
  wake_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (epoll_ < 0 || wake_ < 0)
    throw std::runtime_error(std::string("the front door: ") + std::strerror(errno));
  interest(listener_, listener_events_, EPOLLIN, listener_tag);
  epoll_event waking = event_of(EPOLLIN, wake_tag);
  ::epoll_ctl(epoll_, EPOLL_CTL_ADD, wake_, &waking);
  thread_ = std::thread([this, setup = std::move(thread_setup)] {
    if (setup) setup();
    run();
  });
}

void FrontDoor::close() {
  if (!thread_.joinable()) return;
  closing_.store(true);
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t woken = ::write(wake_, &one, sizeof one);
  thread_.join();
  for (const std::unique_ptr<Link>& link : links_)
    if (link->in_use) shut(*link);
  ::close(epoll_);
  ::close(wake_);
}

void FrontDoor::run() {
  std::array<epoll_event, 64> events{};
  while (!closing_.load()) {
    // A twentieth of a second: the deadlines' grain, far under any of them.
    const int n = ::epoll_wait(epoll_, events.data(), static_cast<int>(events.size()), 50);
    const std::int64_t now = rt::monotonic_ns();
    for (int k = 0; k < n; ++k) {
      const std::uint64_t tag = events[static_cast<std::size_t>(k)].data.u64;
      if (tag == wake_tag) return;
      if (tag == listener_tag) {
        accept_all(now);
        continue;
      }
      Link& link = *links_[tag >> 1];
      if (link.in_use) pump(link, now);
    }
    sweep(now);
  }
}

// The stranger to close when there are too many: the one quiet the longest either way (an idle
// one before a trickling one or a tokenless viewer's stream), never `spared`.
FrontDoor::Link* FrontDoor::quietest_stranger(const Link* spared) {
  const auto last_heard = [](const Link& l) { return std::max(l.heard_ns, l.active_ns); };
  Link* quietest = nullptr;
  for (const std::unique_ptr<Link>& link : links_)
    if (link->in_use && !link->authenticated && link.get() != spared &&
        (quietest == nullptr || last_heard(*link) < last_heard(*quietest)))
      quietest = link.get();
  return quietest;
}

std::size_t FrontDoor::strangers_relayed() const {
  return static_cast<std::size_t>(
      std::count_if(links_.begin(), links_.end(), [](const std::unique_ptr<Link>& l) {
        return l->in_use && !l->authenticated && l->upstream >= 0;
      }));
}

// A client sends its request as soon as it is connected, so it is usually there at accept: read
// at once, a token holder's connection never counts against the strangers' cap, and an e-stop
// is answered before the next connection is even accepted.
void FrontDoor::accept_all(std::int64_t now_ns) {
  while (true) {
    const int fd = ::accept4(listener_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) {
      // Out of descriptors the listener stays readable: it rests a moment rather than spin.
      if (errno == EMFILE || errno == ENFILE) {
        interest(listener_, listener_events_, 0, listener_tag);
        listener_rests_until_ns_ = now_ns + 10 * ms;
      }
      return;  // EAGAIN: none left
    }
    if (open_.load() >= limits_.connections) {
      if (Link* quietest = quietest_stranger(nullptr)) shut(*quietest);
    }
    const auto free = std::find_if(links_.begin(), links_.end(),
                                   [](const std::unique_ptr<Link>& l) { return !l->in_use; });
    if (free == links_.end()) {  // every place holds the token: no stranger takes one
      ::close(fd);
      continue;
    }
    Link& link = **free;
    const std::size_t slot = link.slot;
    link = Link{};
    link.slot = slot;
    link.in_use = true;
    link.client = fd;
    link.heard_ns = now_ns;
    link.active_ns = now_ns;
    link.head.resize(limits_.head_bytes);
    link.to_upstream.bytes.resize(to_upstream_bytes);
    link.to_client.bytes.resize(to_client_bytes);
    set_nodelay(fd);
    interest(fd, link.client_events, EPOLLIN, link.slot << 1);
    open_.fetch_add(1);
    unauthenticated_.fetch_add(1);
    pump(link, now_ns);
    if (link.in_use && !link.authenticated && unauthenticated_.load() > limits_.unauthenticated) {
      Link* quietest = quietest_stranger(&link);
      shut(quietest != nullptr ? *quietest : link);
    }
  }
}

void FrontDoor::pump(Link& link, std::int64_t now_ns) {
  bool progress = true;
  while (progress && link.in_use) {
    progress = read_client(link, now_ns);
    if (link.in_use) progress = relay_upstream(link, now_ns) || progress;
  }
  if (link.in_use) watch(link);
}

bool FrontDoor::read_client(Link& link, std::int64_t now_ns) {
  if (link.closing || link.client_done) return false;
  if (link.in_body) {
    take_body(link, now_ns);
    if (link.in_body && link.head_len == 0 && link.to_upstream.room() > 0) {
      const std::size_t want = std::min(link.to_upstream.room(), link.body_left);
      const ssize_t got =
          ::recv(link.client, link.to_upstream.bytes.data() + link.to_upstream.end, want, 0);
      if (got == 0 || (got < 0 && errno != EAGAIN && errno != EINTR)) {  // a body cut short
        shut(link);
        return false;
      }
      if (got < 0) return false;
      link.heard_ns = now_ns;
      link.to_upstream.end += static_cast<std::size_t>(got);
      link.body_left -= static_cast<std::size_t>(got);
      take_body(link, now_ns);
      return true;
    }
    return false;
  }
  if (link.has_whole_head() && take_head(link, now_ns)) return true;
  if (!link.in_use || link.closing || (link.has_whole_head() && !link.awaiting_body)) return false;
  if (link.head_len == link.head.size()) {
    answer(link, {431, R"({"error":"a request head over )" + std::to_string(link.head.size()) +
                           R"( bytes"})"});
    return true;
  }
  const ssize_t got =
      ::recv(link.client, link.head.data() + link.head_len, link.head.size() - link.head_len, 0);
  if (got == 0 && link.head_len == 0 && link.upstream >= 0) {
    link.client_done = true;  // it shut its side after its requests: their answers still go
    return true;
  }
  if (got == 0 || (got < 0 && errno != EAGAIN && errno != EINTR)) {
    shut(link);
    return false;
  }
  if (got < 0) return false;
  link.heard_ns = now_ns;
  if (link.request_from_ns < 0) link.request_from_ns = now_ns;
  link.head_len += static_cast<std::size_t>(got);
  return true;
}

// A whole head at the front of `head`: answered here (urgent, malformed), or relayed once the
// upstream buffer has room for it.
bool FrontDoor::take_head(Link& link, std::int64_t now_ns) {
  const std::string_view bytes(link.head.data(), link.head_len);
  const std::size_t head_end = bytes.find("\r\n\r\n") + 4;
  RequestHead head;
  if (!parse_request_head(bytes.substr(0, head_end), head)) {
    answer(link, {400, R"({"error":"not an HTTP/1 request"})"});
    return true;
  }
  if (head.chunked) {
    answer(link, {501, R"({"error":"a chunked request body is not taken: send Content-Length"})"});
    return true;
  }
  for (const Route& route : urgent_) {
    if (head.method != "POST" || head.path != route.path) continue;
    RequestHead by_header = head;  // a state-changing call carries the token in its header
    by_header.query_token = {};
    answer(link, authentic_(by_header) ? route.act() : DoorAnswer{401, route.unauthorised});
    return true;
  }
  const bool authentic = authentic_(head);
  const bool stranger = !link.authenticated && !authentic;
  link.awaiting_body = false;
  if (stranger) {
    // A stranger's request goes across whole or not at all, and only so many at once: so no
    // stranger holds a request thread for longer than the server takes to answer it.
    if (head_end + head.content_length > link.head.size()) {
      answer(link, {413, R"({"error":"a request without the token over )" +
                             std::to_string(link.head.size()) + R"( bytes"})"});
      return true;
    }
    if (link.head_len < head_end + head.content_length) {
      link.awaiting_body = true;
      return false;
    }
    if (link.upstream < 0 && strangers_relayed() >= limits_.strangers_relayed) {
      answer(link, {503, R"({"error":"busy with other requests without the token; try again"})"});
      return true;
    }
  }
  const std::size_t relayed = head_end + close_header.size();
  if (link.to_upstream.room() < relayed) return false;  // the previous body is still going out
  if (link.upstream < 0 && !connect_upstream(link)) {
    answer(link, {502, R"({"error":"the server behind the door does not answer"})"});
    return true;
  }
  if (authentic && !link.authenticated) {
    link.authenticated = true;
    unauthenticated_.fetch_sub(1);
  }
  // Each request alone on its connection to the server, which closes once it has answered (and
  // the client's with it): a request thread is held while it answers or streams, never through
  // a keep-alive wait, which with a browser's six connections took the workbench's four threads.
  // After the request line, ahead of any Connection header of the request's own.
  const std::size_t line_end = bytes.find("\r\n") + 2;
  link.to_upstream.append(link.head.data(), line_end);
  link.to_upstream.append(close_header.data(), close_header.size());
  link.to_upstream.append(link.head.data() + line_end, head_end - line_end);
  std::memmove(link.head.data(), link.head.data() + head_end, link.head_len - head_end);
  link.head_len -= head_end;
  link.body_left = head.content_length;
  link.in_body = true;
  take_body(link, now_ns);
  return true;
}

// The body's bytes read with the head go first; once all have, the request is relayed whole.
void FrontDoor::take_body(Link& link, std::int64_t now_ns) {
  const std::size_t n = std::min({link.head_len, link.body_left, link.to_upstream.room()});
  if (n > 0) {
    link.to_upstream.append(link.head.data(), n);
    std::memmove(link.head.data(), link.head.data() + n, link.head_len - n);
    link.head_len -= n;
    link.body_left -= n;
  }
  if (link.body_left > 0) return;
  link.in_body = false;
  link.active_ns = now_ns;
  link.request_from_ns = link.head_len > 0 ? now_ns : -1;  // the next request has begun
}

bool FrontDoor::connect_upstream(Link& link) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) return false;
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(static_cast<std::uint16_t>(upstream_port_));
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&to), sizeof to) != 0 &&
      errno != EINPROGRESS) {
    ::close(fd);
    return false;
  }
  set_nodelay(fd);
  link.upstream = fd;
  link.connecting = true;
  interest(fd, link.upstream_events, EPOLLOUT, (link.slot << 1) | 1);
  return true;
}

// The link's connection to the server closed, and out of the epoll set with it.
void FrontDoor::drop_upstream(Link& link) {
  if (link.upstream < 0) return;
  ::close(link.upstream);
  link.upstream = -1;
  link.upstream_events = 0;
}

// Both ways across the door: the request's bytes to the server, its answer's to the client.
bool FrontDoor::relay_upstream(Link& link, std::int64_t now_ns) {
  bool progress = false;
  if (link.upstream >= 0 && link.connecting) {
    pollfd ready{link.upstream, POLLOUT, 0};
    if (::poll(&ready, 1, 0) != 1) return false;
    int error = 0;
    socklen_t size = sizeof error;
    ::getsockopt(link.upstream, SOL_SOCKET, SO_ERROR, &error, &size);
    if (error != 0) {
      answer(link, {502, R"({"error":"the server behind the door does not answer"})"});
      return true;
    }
    link.connecting = false;
  }
  while (link.upstream >= 0 && link.to_upstream.pending() > 0) {
    const ssize_t sent =
        ::send(link.upstream, link.to_upstream.bytes.data() + link.to_upstream.begin,
               link.to_upstream.pending(), MSG_NOSIGNAL);
    if (sent < 0 && (errno == EAGAIN || errno == EINTR)) break;
    if (sent <= 0) {  // the server went: what it said goes out, then the client's side closes
      drop_upstream(link);
      link.closing = true;
      break;
    }
    link.to_upstream.begin += static_cast<std::size_t>(sent);
    progress = true;
  }
  while (link.upstream >= 0 && link.to_client.room() > 0) {
    const ssize_t got = ::recv(link.upstream, link.to_client.bytes.data() + link.to_client.end,
                               link.to_client.room(), 0);
    if (got < 0 && (errno == EAGAIN || errno == EINTR)) break;
    if (got <= 0) {  // the server closed: what it said goes out, then the client's side closes
      drop_upstream(link);
      link.closing = true;
      break;
    }
    link.to_client.end += static_cast<std::size_t>(got);
    progress = true;
  }
  while (link.to_client.pending() > 0) {
    const ssize_t sent = ::send(link.client, link.to_client.bytes.data() + link.to_client.begin,
                                link.to_client.pending(), MSG_NOSIGNAL);
    if (sent < 0 && (errno == EAGAIN || errno == EINTR)) break;
    if (sent <= 0) {
      shut(link);
      return false;
    }
    link.to_client.begin += static_cast<std::size_t>(sent);
    link.active_ns = now_ns;
    progress = true;
  }
  if (link.closing && link.to_client.pending() == 0) {
    shut(link);
    return false;
  }
  return progress;
}

// The door's own answer; the connection closes once it has gone out.
void FrontDoor::answer(Link& link, const DoorAnswer& answer) {
  const std::string response =
      "HTTP/1.1 " + std::to_string(answer.status) + " " + reason_of(answer.status) +
      "\r\nContent-Type: application/json\r\nCache-Control: no-store\r\n"
      "Content-Length: " +
      std::to_string(answer.json.size()) + "\r\nConnection: close\r\n\r\n" + answer.json;
  drop_upstream(link);
  link.to_client.begin = link.to_client.end = 0;  // nothing else of this connection goes out
  link.to_client.append(response.data(), std::min(response.size(), link.to_client.bytes.size()));
  link.closing = true;
  link.active_ns = rt::monotonic_ns();  // from now it has request_ms to take the answer
}

// Level-triggered interest in exactly what the link can use now. A side with nothing to do is
// taken off the set: epoll reports a reset or hang-up whatever the interest, and a side the door
// would not then read or write would wake it for ever.
void FrontDoor::interest(int fd, std::uint32_t& current, std::uint32_t wanted, std::uint64_t tag) {
  if (wanted == current) return;
  epoll_event event = event_of(wanted, tag);
  const int op = current == 0 ? EPOLL_CTL_ADD : wanted == 0 ? EPOLL_CTL_DEL : EPOLL_CTL_MOD;
  ::epoll_ctl(epoll_, op, fd, &event);
  current = wanted;
}

void FrontDoor::watch(Link& link) {
  std::uint32_t client = link.to_client.pending() > 0 ? std::uint32_t{EPOLLOUT} : 0;
  const bool reading =
      link.in_body ? link.to_upstream.room() > 0 : !link.has_whole_head() || link.awaiting_body;
  if (!link.closing && !link.client_done && reading) client |= EPOLLIN;
  interest(link.client, link.client_events, client, link.slot << 1);
  if (link.upstream < 0) return;
  std::uint32_t upstream = link.to_client.room() > 0 ? std::uint32_t{EPOLLIN} : 0;
  if (link.connecting || link.to_upstream.pending() > 0) upstream |= EPOLLOUT;
  interest(link.upstream, link.upstream_events, upstream, (link.slot << 1) | 1);
}

void FrontDoor::shut(Link& link) {
  if (!link.in_use) return;
  ::close(link.client);
  if (link.upstream >= 0) ::close(link.upstream);
  if (!link.authenticated) unauthenticated_.fetch_sub(1);
  open_.fetch_sub(1);
  const std::size_t slot = link.slot;
  link = Link{};
  link.slot = slot;
}

// A connection without the token has `request_ms` for each request and `idle_ms` with nothing
// in flight; one the door answered has `request_ms` to take its answer. Token holders have none.
void FrontDoor::sweep(std::int64_t now_ns) {
  if (listener_events_ == 0 && now_ns > listener_rests_until_ns_)
    interest(listener_, listener_events_, EPOLLIN, listener_tag);
  for (const std::unique_ptr<Link>& l : links_) {
    Link& link = *l;
    if (!link.in_use || (link.authenticated && !link.closing)) continue;
    const bool overdue = link.closing ? now_ns - link.active_ns > limits_.request_ms * ms
                         : link.request_from_ns >= 0
                             ? now_ns - link.request_from_ns > limits_.request_ms * ms
                             : now_ns - link.active_ns > limits_.idle_ms * ms;
    if (overdue) shut(link);
  }
}

}  // namespace rgbt::op
