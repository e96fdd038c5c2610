// The console's HTTP side: routes, the viewer limit, and the calls turned into loop commands or
// turntable requests; the token, the limits and the compiled-in files are the shared layer's.
#include "operator/console/console.h"

#include <stdexcept>

#include "base/json.h"

// Last: it brings <resolv.h>, whose `_res` macro would rewrite Eigen's parameters of that name.
#include <httplib.h>

namespace rgbt::op {
namespace {

using namespace std::chrono_literals;

constexpr const char* boundary = "rgbtframe";
// A table this close to a soft limit has braked onto it: a jog further that way is refused.
constexpr double at_limit_deg = 0.05;

using rig::LoopCommandKind;
using rig::RecordingControl;

// The table's state as the operator reads it.
nlohmann::json table_json(const rig::TableStatus& table) {
  return {{"angle_deg", table.angle_deg},
          {"rate_deg_s", table.rate_deg_s},
          {"state", table.state},
          {"reason", table.reason},
          {"homed", table.homed},
          {"soft_limits_deg", {table.soft_min_deg, table.soft_max_deg}}};
}

void refuse_when_held(const rig::TableStatus& table, const std::string& call) {
  if (table.held)
    throw Refusal{409,
                  call + ": the table is held: " + table.reason + "; POST /api/estop/clear first"};
}

// A jog that way would only press the table against the soft limit it has braked onto.
void refuse_beyond_limit(const rig::TableStatus& table, int direction) {
  if (!table.homed) return;  // the limits hold once homed
  const bool at_max = direction > 0 && table.angle_deg >= table.soft_max_deg - at_limit_deg;
  const bool at_min = direction < 0 && table.angle_deg <= table.soft_min_deg + at_limit_deg;
  if (at_max || at_min)
    throw Refusal{409, "direction: the table is at " + base::json_number(table.angle_deg) +
                           " deg, its soft limit turntable." +
                           (at_max ? "soft_max_deg" : "soft_min_deg") + "; jog the other way"};
}

}  // namespace

Console::Console(const ConsoleSettings& settings, rig::TableControl& table, int width, int height)
    : settings_(settings),
      table_(table),
      width_(width),
      height_(height),
      frames_(width, height, static_cast<std::int64_t>(1e9 / settings.view_fps)),
      encoder_(frames_, settings, width, height),
      // viewers cannot take every thread: four stay for the control calls
      server_(settings, "console", console_assets(),
              static_cast<std::size_t>(settings.max_viewers) + 4) {
  routes();
  server_.listen();
}

Console::~Console() {
  stopping_.store(true);
  server_.stop();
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
  status["table"] = table_json(table_.status());
  status["frame"] = {{"width", width_}, {"height", height_}};
  status["viewers"] = viewers_.load();
  if (recording_ != nullptr) status["recording"] = recording_->json();
  status["read_only_without_token"] = settings_.read_only_without_token;
  return status;
}

void Console::routes() {
  server_.read("/api/status", [this](const httplib::Request&) { return status_json(); });
  stream_route("/stream/visible", ViewBand::visible);
  stream_route("/stream/infrared", ViewBand::infrared);
  stream_route("/stream/blend", ViewBand::blend);
  event_route();
  tracking_routes();
  table_routes();
  record_routes();
}

void Console::stream_route(const char* path, ViewBand band) {
  server_.http().Get(path, [this, band](const httplib::Request& req, httplib::Response& res) {
    if (!server_.may_read(req, res) || !admit_viewer(true, res)) return;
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
  server_.http().Get("/events", [this](const httplib::Request& req, httplib::Response& res) {
    if (!server_.may_read(req, res) || !admit_viewer(false, res)) return;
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

void Console::send(const rig::LoopCommand& command) {
  if (!commands_.send(command))
    throw Refusal{503, "the loop has not yet taken the commands before; try again"};
}

void Console::tracking_routes() {
  server_.post("/api/target", [this](const nlohmann::json& body) {
    const std::string band = choice_of(body, "band", {"visible", "infrared"});
    const Box box = box_of(body, width_, height_);
    send({LoopCommandKind::target, box, 0});
    return nlohmann::json{{"target", body["box"]}, {"band", band}};
  });
  server_.post("/api/track/stop", [this](const nlohmann::json&) {
    send({LoopCommandKind::stop_tracking, {}, 0});
    return nlohmann::json{{"tracking", false}};
  });
}

void Console::table_routes() {
  server_.post("/api/table/jog", [this](const nlohmann::json& body) {
    const std::string way = choice_of(body, "direction", {"left", "right"});
    const int direction = way == "right" ? 1 : -1;  // right: clockwise, as the DIR line counts
    const rig::TableStatus table = table_.status();
    refuse_when_held(table, "table/jog");
    refuse_beyond_limit(table, direction);
    send({LoopCommandKind::jog, {}, direction * settings_.jog_rate_deg_s});
    return nlohmann::json{{"jog", way}, {"rate_deg_s", direction * settings_.jog_rate_deg_s}};
  });
  server_.post("/api/table/stop", [this](const nlohmann::json&) {
    send({LoopCommandKind::stop_table, {}, 0});
    return nlohmann::json{{"table", "stopping"}};
  });
  server_.post("/api/table/home", [this](const nlohmann::json&) {
    refuse_when_held(table_.status(), "table/home");
    send({LoopCommandKind::home, {}, 0});
    return nlohmann::json{{"table", "homing"}};
  });
  // Straight to the turntable (TableControl::estop), whatever the loop is doing, on the front
  // door's own thread, whatever holds the request threads; answered once the latch holds.
  server_.urgent("/api/estop", [this](const nlohmann::json&) {
    if (!table_.estop())
      throw Refusal{503, "asked for, but the turntable's step thread has not latched it within " +
                             std::to_string(rig::TableControl::latch_wait_ms) +
                             " ms; it latches at its next service"};
    return nlohmann::json{{"estop", "latched"}};
  });
  server_.post("/api/estop/clear", [this](const nlohmann::json&) {
    if (!table_.status().held) throw Refusal{409, "no e-stop is latched"};
    table_.clear_estop();
    return nlohmann::json{{"estop", "clear requested"}};
  });
}

// A bad name is the caller's (400); what the disk or the folder refuses is the rig's state (409),
// said as the recorder says it.
nlohmann::json Console::record(const std::function<nlohmann::json(RecordingControl&)>& act) {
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
  server_.post("/api/record/start", [this](const nlohmann::json& body) {
    if (!body.contains("name"))
      throw Refusal{400, "name: missing (the session's folder under console.record_root)"};
    if (!body["name"].is_string())
      throw Refusal{400, "name: " + body["name"].dump() + " is not text"};
    return record(
        [&body](RecordingControl& r) { return r.start(body["name"].get<std::string>()); });
  });
  server_.post("/api/record/stop", [this](const nlohmann::json&) {
    return record([](RecordingControl& r) { return r.stop(); });
  });
}

}  // namespace rgbt::op
