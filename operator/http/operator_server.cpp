// The shared HTTP layer: the token's making and checking, bounded input, the compiled-in files,
// and the calls' JSON answers and refusals.
#include "operator/http/operator_server.h"

#include <fcntl.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <utility>

#include "base/json.h"
#include "operator/http/listen_settings.h"

// Last: it brings <resolv.h>, whose `_res` macro would rewrite Eigen's parameters of that name.
#include <httplib.h>

namespace rgbt::op {

namespace {

constexpr std::size_t max_body_bytes = 4096;  // the largest call is a box or a cut: under 100 bytes
constexpr std::size_t max_headers = 64;

std::string errno_text() { return std::strerror(errno); }

std::string new_token(const std::string& role) {
  unsigned char bytes[16];
  if (getrandom(bytes, sizeof bytes, 0) != static_cast<ssize_t>(sizeof bytes))
    throw std::runtime_error(role + ": no random bytes for a token: " + errno_text());
  static constexpr char hex[] = "0123456789abcdef";
  std::string token;
  for (const unsigned char b : bytes) {
    token += hex[b >> 4];
    token += hex[b & 15];
  }
  return token;
}

// Beside the rig's runtime files: systemd's RuntimeDirectory, the user's, else the temporary one.
std::filesystem::path default_token_file(const std::string& role, int port) {
  const char* folder = std::getenv("RUNTIME_DIRECTORY");
  if (folder == nullptr) folder = std::getenv("XDG_RUNTIME_DIR");
  const std::filesystem::path root =
      folder != nullptr ? std::filesystem::path(folder) : std::filesystem::temp_directory_path();
  return root / ("rgbt-rig-" + role + "-" + std::to_string(port) + ".token");
}

// Written afresh, owner-only: an old file (or a link planted in its place) is removed first and
// the new one created exclusively, so the token never lands where someone else can read it.
void write_private(const std::filesystem::path& file, const std::string& token,
                   const std::string& role) {
  const std::string what = ": cannot write the " + role + " token: ";
  if (::unlink(file.c_str()) != 0 && errno != ENOENT)
    throw std::runtime_error(file.string() + what + errno_text());
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600);
  if (fd < 0) throw std::runtime_error(file.string() + what + errno_text());
  const std::string line = token + "\n";
  const bool written = ::write(fd, line.data(), line.size()) == static_cast<ssize_t>(line.size());
  ::close(fd);
  if (!written) throw std::runtime_error(file.string() + what + errno_text());
}

std::string read_private(const std::filesystem::path& file, const std::string& role) {
  struct stat info {};
  if (::stat(file.c_str(), &info) != 0)
    throw std::runtime_error(file.string() + ": cannot read the " + role +
                             " token: " + errno_text());
  if ((info.st_mode & 077) != 0)
    throw std::runtime_error(file.string() + ": the " + role +
                             " token is readable by others; chmod 600 " + file.string());
  std::ifstream in(file);
  std::string token;
  std::getline(in, token);
  if (token.size() < min_token_chars)
    throw std::runtime_error(file.string() + ": a " + role + " token of " +
                             std::to_string(token.size()) + " characters; at least " +
                             std::to_string(min_token_chars) + " are needed");
  return token;
}

// The token a request carries: "Authorization: Bearer TOKEN", or, for a view, the query's
// `token` (an <img> or an EventSource cannot set headers). A state-changing call must use the
// header, which a page of another origin cannot send here without a CORS grant this server
// never gives.
std::string carried_token(const httplib::Request& req, bool query_allowed) {
  const std::string auth = req.get_header_value("Authorization");
  if (auth.rfind("Bearer ", 0) == 0) return auth.substr(7);
  if (query_allowed && req.has_param("token")) return req.get_param_value("token");
  return "";
}

nlohmann::json body_of(const httplib::Request& req) {
  nlohmann::json body;
  try {
    body = base::parse_json(req.body, "the body");
  } catch (const std::exception& e) {
    throw Refusal{400, e.what()};
  }
  if (!body.is_object()) throw Refusal{400, "the body: expected a JSON object"};
  return body;
}

}  // namespace

std::string console_token(const ListenSettings& settings, int port, std::string& where,
                          const std::string& role) {
  if (!settings.token.empty()) {
    where = role + ".token in the configuration";
    return settings.token;
  }
  const std::filesystem::path file = settings.token_file.empty()
                                         ? default_token_file(role, port)
                                         : std::filesystem::path(settings.token_file);
  where = file.string();
  if (!settings.token_file.empty() && std::filesystem::exists(file))
    return read_private(file, role);
  const std::string token = new_token(role);
  write_private(file, token, role);
  return token;
}

bool same_token(const std::string& a, const std::string& b) {
  unsigned char differ = a.size() == b.size() ? 0 : 1;
  const std::size_t n = std::max(a.size(), b.size());
  for (std::size_t i = 0; i < n; ++i) {
    const char x = i < a.size() ? a[i] : '\0';
    const char y = i < b.size() ? b[i] : '\0';
    differ |= static_cast<unsigned char>(x ^ y);
  }
  return differ == 0;
}

std::string choice_of(const nlohmann::json& body, const char* key,
                      std::initializer_list<const char*> choices) {
  std::string known;
  for (const char* c : choices) known += (known.empty() ? "" : " or ") + std::string(c);
  if (!body.contains(key)) throw Refusal{400, std::string(key) + ": missing (" + known + ")"};
  const nlohmann::json& value = body[key];
  if (value.is_string())
    for (const char* c : choices)
      if (value.get<std::string>() == c) return c;
  throw Refusal{400, std::string(key) + ": " + value.dump() + " is not " + known};
}

Box box_of(const nlohmann::json& body, int width, int height) {
  if (!body.contains("box")) throw Refusal{400, "box: missing ([x, y, w, h], 1-based pixels)"};
  const nlohmann::json& b = body["box"];
  if (!b.is_array() || b.size() != 4 ||
      !std::all_of(b.begin(), b.end(), [](const nlohmann::json& v) { return v.is_number(); }))
    throw Refusal{400, "box: " + b.dump() + " is not [x, y, w, h], four numbers"};
  const Box box{b[0].get<double>(), b[1].get<double>(), b[2].get<double>(), b[3].get<double>()};
  if (box.w <= 0 || box.h <= 0)
    throw Refusal{400, "box: " + b.dump() + " has no size (w and h must be positive)"};
  if (box.x < 1 || box.y < 1 || box.x + box.w - 1 > width || box.y + box.h - 1 > height)
    throw Refusal{400, "box: " + b.dump() + " does not lie inside the " + std::to_string(width) +
                           "x" + std::to_string(height) + " frame (1-based x, y)"};
  return box;
}

std::size_t frame_number_of(const nlohmann::json& body, const char* key) {
  if (!body.contains(key)) throw Refusal{400, std::string(key) + ": missing (a frame, from 1)"};
  const nlohmann::json& v = body[key];
  if (!v.is_number_integer() || v.get<long long>() < 1)
    throw Refusal{400, std::string(key) + ": " + v.dump() + " is not a frame number (from 1)"};
  return v.get<std::size_t>();
}

bool flag_of(const nlohmann::json& body, const char* key) {
  if (!body.contains(key)) throw Refusal{400, std::string(key) + ": missing (true or false)"};
  if (!body[key].is_boolean())
    throw Refusal{400, std::string(key) + ": " + body[key].dump() + " is not true or false"};
  return body[key].get<bool>();
}

void answer(httplib::Response& res, int status, const nlohmann::json& body) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(body.dump(), "application/json");
}

namespace {

// The door on the settings' address: a refusal to bind says where, as the operator wrote it.
FrontDoor door_at(const ListenSettings& settings, const std::string& role, DoorLimits limits) {
  try {
    return FrontDoor(settings.address,
                     settings.port == ListenSettings::any_free_port ? 0 : settings.port, limits);
  } catch (const std::runtime_error&) {
    throw std::runtime_error(role + ": cannot listen on " + settings.address + ":" +
                             std::to_string(settings.port) +
                             " (in use, or not an address of this machine)");
  }
}

// What a call answers: its JSON, or a refusal's status and reason naming the call.
std::pair<int, nlohmann::json> outcome(const char* path, const OperatorServer::Call& act,
                                       const httplib::Request* req) {
  try {
    const nlohmann::json body =
        req == nullptr || req->body.empty() ? nlohmann::json::object() : body_of(*req);
    return {200, act(body)};
  } catch (const Refusal& refusal) {
    return {refusal.status, {{"error", std::string(path) + ": " + refusal.why}}};
  } catch (const std::invalid_argument& refused) {
    return {400, {{"error", std::string(path) + ": " + refused.what()}}};
  }
}

const char* const missing_token = "missing or wrong token (Authorization: Bearer …)";

}  // namespace

OperatorServer::OperatorServer(const ListenSettings& settings, const std::string& role,
                               std::span<const PageAsset> assets, std::size_t threads,
                               DoorLimits limits)
    : settings_(settings),
      role_(role),
      door_(door_at(settings, role, limits)),
      server_(std::make_unique<httplib::Server>()) {
  server_->new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  server_->set_payload_max_length(max_body_bytes);
  server_->set_read_timeout(2, 0);
  server_->set_write_timeout(2, 0);  // a viewer stalled this long is dropped, never queued for
  server_->set_pre_routing_handler([](const httplib::Request& req, httplib::Response& res) {
    if (req.headers.size() <= max_headers) return httplib::Server::HandlerResponse::Unhandled;
    answer(res, 431, {{"error", "more than " + std::to_string(max_headers) + " headers"}});
    return httplib::Server::HandlerResponse::Handled;
  });
  for (const PageAsset& asset : assets) {
    server_->Get(
        std::string(asset.path), [&asset](const httplib::Request&, httplib::Response& res) {
          res.set_header("Cache-Control", "no-store");
          res.set_header("X-Content-Type-Options", "nosniff");
          res.set_header("Content-Security-Policy", "default-src 'self'");
          res.set_content(asset.bytes.data(), asset.bytes.size(), std::string(asset.content_type));
        });
  }
  port_ = door_.port();
  pool_port_ = server_->bind_to_any_port("127.0.0.1");
  if (pool_port_ < 0)
    throw std::runtime_error(role + ": cannot listen on the loopback behind the front door");
  token_ = console_token(settings, port_, token_where_, role);
}

OperatorServer::~OperatorServer() { stop(); }

void OperatorServer::listen() {
  // The listener makes the request threads, which take its CPU and niceness.
  listener_ = std::thread([this] {
    operator_thread_setup(settings_, "http", 10);
    server_->listen_after_bind();
  });
  // Running before the door opens: cpp-httplib's stop() does nothing to a server not yet
  // running, so a room closed at once (the door may answer everything itself) would wait for
  // ever on a listener that starts after it.
  for (int waited_ms = 0; !server_->is_running() && waited_ms < 2000; ++waited_ms)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  const auto authentic = [this](const RequestHead& head) {
    return same_token(std::string(head.bearer), token_) ||
           same_token(std::string(head.query_token), token_);
  };
  // It carries the e-stop: the largest share of the operator's threads.
  door_.open(pool_port_, authentic, [this] { operator_thread_setup(settings_, "door", 5); });
}

void OperatorServer::stop() {
  door_.close();
  server_->stop();
  if (listener_.joinable()) listener_.join();
}

std::string OperatorServer::url() const {
  return "http://" + settings_.address + ":" + std::to_string(port_) + "/";
}

bool OperatorServer::may_read(const httplib::Request& req, httplib::Response& res) const {
  if (settings_.read_only_without_token || same_token(carried_token(req, true), token_))
    return true;
  answer(res, 401, {{"error", "the " + role_ + "'s token is needed to watch or read"}});
  return false;
}

void OperatorServer::post(const char* path, const Call& act) {
  server_->Post(path, [this, path, act](const httplib::Request& req, httplib::Response& res) {
    if (!same_token(carried_token(req, false), token_))
      return answer(res, 401, {{"error", missing_token}});
    const auto [status, body] = outcome(path, act, &req);
    answer(res, status, body);
  });
}

void OperatorServer::urgent(const char* path, const Call& act) {
  door_.urgent(
      path,
      [path, act] {
        const auto [status, body] = outcome(path, act, nullptr);
        return DoorAnswer{status, body.dump()};
      },
      nlohmann::json{{"error", missing_token}}.dump());
}

void OperatorServer::read(const char* path,
                          const std::function<nlohmann::json(const httplib::Request&)>& look) {
  server_->Get(path, [this, look](const httplib::Request& req, httplib::Response& res) {
    if (may_read(req, res)) answer(res, 200, look(req));
  });
}

}  // namespace rgbt::op
