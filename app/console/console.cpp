// The console's HTTP side: routes, the token, the viewer limit, and the calls turned into loop
// commands or turntable requests.
#include "app/console/console.h"

#include <fcntl.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "app/console/console_assets.h"
#include "app/input_limits.h"
#include "app/rig_loop.h"
#include "base/json.h"

// Last: it brings <resolv.h>, whose `_res` macro would rewrite Eigen's parameters of that name.
#include <httplib.h>

namespace rgbt::app {
namespace {

using namespace std::chrono_literals;

// A request refused: its HTTP status and the reason, naming the field where there is one.
struct Refusal {
  int status;
  std::string why;
};

constexpr std::size_t max_body_bytes = 4096;  // the largest call is a box: under 100 bytes
constexpr std::size_t max_headers = 64;
constexpr const char* boundary = "rgbtframe";
// A table this close to a soft limit has braked onto it: a jog further that way is refused.
constexpr double at_limit_deg = 0.05;

std::string errno_text() { return std::strerror(errno); }

std::string new_token() {
  unsigned char bytes[16];
  if (getrandom(bytes, sizeof bytes, 0) != static_cast<ssize_t>(sizeof bytes))
    throw std::runtime_error("console: no random bytes for a token: " + errno_text());
  static constexpr char hex[] = "0123456789abcdef";
  std::string token;
  for (const unsigned char b : bytes) {
    token += hex[b >> 4];
    token += hex[b & 15];
  }
  return token;
}

// Beside the rig's runtime files: systemd's RuntimeDirectory, the user's, else the temporary one.
std::filesystem::path default_token_file(int port) {
  const char* folder = std::getenv("RUNTIME_DIRECTORY");
  if (folder == nullptr) folder = std::getenv("XDG_RUNTIME_DIR");
  const std::filesystem::path root =
      folder != nullptr ? std::filesystem::path(folder) : std::filesystem::temp_directory_path();
  return root / ("rgbt-rig-console-" + std::to_string(port) + ".token");
}

// Written afresh, owner-only: an old file (or a link planted in its place) is removed first and
// the new one created exclusively, so the token never lands where someone else can read it.
void write_private(const std::filesystem::path& file, const std::string& token) {
  if (::unlink(file.c_str()) != 0 && errno != ENOENT)
    throw std::runtime_error(file.string() + ": cannot replace the console token: " + errno_text());
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0600);
  if (fd < 0)
    throw std::runtime_error(file.string() + ": cannot write the console token: " + errno_text());
  const std::string line = token + "\n";
  const bool written = ::write(fd, line.data(), line.size()) == static_cast<ssize_t>(line.size());
  ::close(fd);
  if (!written)
    throw std::runtime_error(file.string() + ": cannot write the console token: " + errno_text());
}

std::string read_private(const std::filesystem::path& file) {
  struct stat info {};
  if (::stat(file.c_str(), &info) != 0)
    throw std::runtime_error(file.string() + ": cannot read the console token: " + errno_text());
  if ((info.st_mode & 077) != 0)
    throw std::runtime_error(
        file.string() + ": the console token is readable by others; chmod 600 " + file.string());
  std::ifstream in(file);
  std::string token;
  std::getline(in, token);
  if (token.size() < min_console_token_chars)
    throw std::runtime_error(file.string() + ": a console token of " +
                             std::to_string(token.size()) + " characters; at least " +
                             std::to_string(min_console_token_chars) + " are needed");
  return token;
}

void answer(httplib::Response& res, int status, const nlohmann::json& body) {
  res.status = status;
  res.set_header("Cache-Control", "no-store");
  res.set_content(body.dump(), "application/json");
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
  if (req.body.empty()) throw Refusal{400, "the body: empty; expected a JSON object"};
  nlohmann::json body;
  try {
    body = base::parse_json(req.body, "the body");
  } catch (const std::exception& e) {
    throw Refusal{400, e.what()};
  }
  if (!body.is_object()) throw Refusal{400, "the body: expected a JSON object"};
  return body;
}

// The text of field `key`, one of `choices` ("visible or infrared").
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

// body.box as a box inside the width × height frame, 1-based like every box file of the rig.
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

// The table's state as the operator reads it: "e-stop" while one is latched.
nlohmann::json table_json(const drivers::Turntable& table) {
  const drivers::TurntableState state = table.state();
  const std::string reason = table.stop_reason();
  const bool estopped = state == drivers::TurntableState::fault && reason.rfind("e-stop", 0) == 0;
  const drivers::TurntableMechanics& m = table.mechanics();
  return {{"angle_deg", table.angle_deg()},
          {"rate_deg_s", table.rate_deg_s()},
          {"state", estopped ? "e-stop" : drivers::to_string(state)},
          {"reason", reason},
          {"homed", table.homed()},
          {"soft_limits_deg", {m.soft_min_deg, m.soft_max_deg}}};
}

void refuse_when_held(const drivers::Turntable& table, const std::string& call) {
  if (table.state() == drivers::TurntableState::fault)
    throw Refusal{409, call + ": the table is held: " + table.stop_reason() +
                           "; POST /api/estop/clear first"};
}

// A jog that way would only press the table against the soft limit it has braked onto.
void refuse_beyond_limit(const drivers::Turntable& table, int direction) {
  if (!table.homed()) return;  // the limits hold once homed
  const drivers::TurntableMechanics& m = table.mechanics();
  const double angle = table.angle_deg();
  const bool at_max = direction > 0 && angle >= m.soft_max_deg - at_limit_deg;
  const bool at_min = direction < 0 && angle <= m.soft_min_deg + at_limit_deg;
  if (at_max || at_min)
    throw Refusal{409, "direction: the table is at " + base::json_number(angle) +
                           " deg, its soft limit turntable." +
                           (at_max ? "soft_max_deg" : "soft_min_deg") + "; jog the other way"};
}

}  // namespace

std::string console_token(const ConsoleSettings& settings, int port, std::string& where) {
  if (!settings.token.empty()) {
    where = "console.token in the configuration";
    return settings.token;
  }
  const std::filesystem::path file = settings.token_file.empty()
                                         ? default_token_file(port)
                                         : std::filesystem::path(settings.token_file);
  where = file.string();
  if (!settings.token_file.empty() && std::filesystem::exists(file)) return read_private(file);
  const std::string token = new_token();
  write_private(file, token);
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

Console::Console(const ConsoleSettings& settings, drivers::Turntable& table, int width, int height)
    : settings_(settings),
      table_(table),
      width_(width),
      height_(height),
      frames_(width, height, static_cast<std::int64_t>(1e9 / settings.view_fps)),
      encoder_(frames_, settings, width, height),
      server_(std::make_unique<httplib::Server>()) {
  const std::size_t threads = static_cast<std::size_t>(settings.max_viewers) + 4;
  server_->new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  server_->set_payload_max_length(max_body_bytes);
  server_->set_read_timeout(2, 0);
  server_->set_write_timeout(2, 0);  // a viewer stalled this long is dropped, never queued for
  routes();
  const std::string where = settings.address + ":" + std::to_string(settings.port);
  port_ = settings.port == ConsoleSettings::any_free_port
              ? server_->bind_to_any_port(settings.address)
              : (server_->bind_to_port(settings.address, settings.port) ? settings.port : -1);
  if (port_ < 0)
    throw std::runtime_error("console: cannot listen on " + where +
                             " (in use, or not an address of this machine)");
  token_ = console_token(settings, port_, token_where_);
  // The listener makes the request threads, which take its CPU and niceness.
  listener_ = std::thread([this] {
    console_thread_setup(settings_, "http", 10);  // they carry the e-stop: not the least share
    server_->listen_after_bind();
  });
}

Console::~Console() {
  stopping_.store(true);
  server_->stop();
  listener_.join();
}

std::string Console::url() const {
  return "http://" + settings_.address + ":" + std::to_string(port_) + "/";
}

bool Console::may_read(const httplib::Request& req, httplib::Response& res) const {
  if (settings_.read_only_without_token || same_token(carried_token(req, true), token_))
    return true;
  answer(res, 401, {{"error", "the console's token is needed to watch or read the status"}});
  return false;
}

bool Console::admit_viewer(bool stream, httplib::Response& res) {
  if (viewers_.fetch_add(1) >= settings_.max_viewers) {
    viewers_.fetch_sub(1);
    answer(res, 503,
           {{"error", "console.max_viewers (" + std::to_string(settings_.max_viewers) +
                          ") are watching already"}});
    return false;
  }
  if (stream && streams_.fetch_add(1) == 0) frames_.watch(true);
  return true;
}

void Console::release_viewer(bool stream) {
  viewers_.fetch_sub(1);
  if (stream && streams_.fetch_sub(1) == 1) frames_.watch(false);
}

nlohmann::json Console::status_json() const {
  nlohmann::json status = status_.json();
  status["table"] = table_json(table_);
  status["frame"] = {{"width", width_}, {"height", height_}};
  status["viewers"] = viewers_.load();
  if (recording_ != nullptr) status["recording"] = recording_->json();
  status["read_only_without_token"] = settings_.read_only_without_token;
  return status;
}

void Console::routes() {
  server_->set_pre_routing_handler([](const httplib::Request& req, httplib::Response& res) {
    if (req.headers.size() <= max_headers) return httplib::Server::HandlerResponse::Unhandled;
    answer(res, 431, {{"error", "more than " + std::to_string(max_headers) + " headers"}});
    return httplib::Server::HandlerResponse::Handled;
  });
  for (const ConsoleAsset& asset : console_assets()) {
    server_->Get(
        std::string(asset.path), [&asset](const httplib::Request&, httplib::Response& res) {
          res.set_header("Cache-Control", "no-store");
          res.set_header("X-Content-Type-Options", "nosniff");
          res.set_header("Content-Security-Policy", "default-src 'self'");
          res.set_content(asset.bytes.data(), asset.bytes.size(), std::string(asset.content_type));
        });
  }
  server_->Get("/api/status", [this](const httplib::Request& req, httplib::Response& res) {
    if (may_read(req, res)) answer(res, 200, status_json());
  });
  stream_route("/stream/visible", ViewBand::visible);
  stream_route("/stream/infrared", ViewBand::infrared);
  stream_route("/stream/blend", ViewBand::blend);
  event_route();
  tracking_routes();
  table_routes();
  record_routes();
}

void Console::stream_route(const char* path, ViewBand band) {
  server_->Get(path, [this, band](const httplib::Request& req, httplib::Response& res) {
    if (!may_read(req, res) || !admit_viewer(true, res)) return;
    res.set_header("Cache-Control", "no-store");
    res.set_chunked_content_provider(
        std::string("multipart/x-mixed-replace; boundary=") + boundary,
        [this, band, seen = std::uint64_t{0}](std::size_t, httplib::DataSink& sink) mutable {
          // The newest picture, or after a second without one the same again: a viewer that
          // went away is found by the failed write, and its place freed.
          const Jpeg jpeg = encoder_.next(band, seen, 1000ms);
          if (jpeg == nullptr || stopping_.load()) return false;
          const std::string head =
              std::string("--") + boundary +
              "\r\nContent-Type: image/jpeg\r\nContent-Length: " + std::to_string(jpeg->size()) +
              "\r\n\r\n";
          return sink.write(head.data(), head.size()) &&
                 sink.write(reinterpret_cast<const char*>(jpeg->data()), jpeg->size()) &&
                 sink.write("\r\n", 2);
        },
        [this](bool) { release_viewer(true); });
  });
}

void Console::event_route() {
  server_->Get("/events", [this](const httplib::Request& req, httplib::Response& res) {
    if (!may_read(req, res) || !admit_viewer(false, res)) return;
    res.set_header("Cache-Control", "no-store");
    res.set_chunked_content_provider(
        "text/event-stream",
        [this](std::size_t, httplib::DataSink& sink) {
          std::this_thread::sleep_for(250ms);  // four a second: a status panel, not a log
          if (stopping_.load()) return false;
          const std::string event = "event: status\ndata: " + status_json().dump() + "\n\n";
          return sink.write(event.data(), event.size());
        },
        [this](bool) { release_viewer(false); });
  });
}

// Each call: the token first, so that without it nothing is read, checked or changed.
void Console::post(const char* path, const Call& act) {
  server_->Post(path, [this, path, act](const httplib::Request& req, httplib::Response& res) {
    if (!same_token(carried_token(req, false), token_))
      return answer(res, 401, {{"error", "missing or wrong token (Authorization: Bearer …)"}});
    try {
      const nlohmann::json body = req.body.empty() ? nlohmann::json::object() : body_of(req);
      answer(res, 200, act(body));
    } catch (const Refusal& refusal) {
      answer(res, refusal.status, {{"error", std::string(path) + ": " + refusal.why}});
    }
  });
}

void Console::send(const LoopCommand& command) {
  if (!commands_.send(command))
    throw Refusal{503, "the loop has not yet taken the commands before; try again"};
}

void Console::tracking_routes() {
  post("/api/target", [this](const nlohmann::json& body) {
    const std::string band = choice_of(body, "band", {"visible", "infrared"});
    const Box box = box_of(body, width_, height_);
    send({LoopCommandKind::target, box, 0});
    return nlohmann::json{{"target", body["box"]}, {"band", band}};
  });
  post("/api/track/stop", [this](const nlohmann::json&) {
    send({LoopCommandKind::stop_tracking, {}, 0});
    return nlohmann::json{{"tracking", false}};
  });
}

void Console::table_routes() {
  post("/api/table/jog", [this](const nlohmann::json& body) {
    const std::string way = choice_of(body, "direction", {"left", "right"});
    const int direction = way == "right" ? 1 : -1;  // right: clockwise, as the DIR line counts
    refuse_when_held(table_, "table/jog");
    refuse_beyond_limit(table_, direction);
    send({LoopCommandKind::jog, {}, direction * settings_.jog_rate_deg_s});
    return nlohmann::json{{"jog", way}, {"rate_deg_s", direction * settings_.jog_rate_deg_s}};
  });
  post("/api/table/stop", [this](const nlohmann::json&) {
    send({LoopCommandKind::stop_table, {}, 0});
    return nlohmann::json{{"table", "stopping"}};
  });
  post("/api/table/home", [this](const nlohmann::json&) {
    refuse_when_held(table_, "table/home");
    send({LoopCommandKind::home, {}, 0});
    return nlohmann::json{{"table", "homing"}};
  });
  // Straight to the turntable's mailbox, as the GPIO line's edge is: it latches at the step
  // thread's next service, whatever the loop is doing.
  post("/api/estop", [this](const nlohmann::json&) {
    table_.estop();
    return nlohmann::json{{"estop", "latched"}};
  });
  post("/api/estop/clear", [this](const nlohmann::json&) {
    if (table_.state() != drivers::TurntableState::fault)
      throw Refusal{409, "no e-stop is latched"};
    table_.reset_fault();  // it clears only once the e-stop input is released too
    return nlohmann::json{{"estop", "clear requested"}};
  });
}

// A bad name is the caller's (400); what the disk or the folder refuses is the rig's state (409),
// said as the recorder says it.
nlohmann::json Console::record(const std::function<nlohmann::json(RecordingSwitch&)>& act) {
  if (recording_ == nullptr)
    throw Refusal{409, "recording needs console.record_root in the configuration"};
  try {
    return act(*recording_);
  } catch (const std::invalid_argument& e) {
    throw Refusal{400, e.what()};
  } catch (const std::exception& e) {
    throw Refusal{409, e.what()};
  }
}

void Console::record_routes() {
  post("/api/record/start", [this](const nlohmann::json& body) {
    if (!body.contains("name"))
      throw Refusal{400, "name: missing (the session's folder under console.record_root)"};
    if (!body["name"].is_string())
      throw Refusal{400, "name: " + body["name"].dump() + " is not text"};
    return record([&body](RecordingSwitch& r) { return r.start(body["name"].get<std::string>()); });
  });
  post("/api/record/stop", [this](const nlohmann::json&) {
    return record([](RecordingSwitch& r) { return r.stop(); });
  });
}

std::function<void(const CycleRecord&)> attach_console(Console& console, RigLoop& loop) {
  loop.view(&console.view());
  loop.take_commands(&console.commands());
  return [&console, &loop](const CycleRecord& record) {
    console.observe(record, {loop.timing().misses(), loop.camera_drops() + loop.records_dropped(),
                             loop.unpaired()});
  };
}

}  // namespace rgbt::app
