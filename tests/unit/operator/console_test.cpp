// The operator's console against the simulated rig's loop on a virtual clock, through real HTTP:
// the token on every state-changing call (and on reads unless configured otherwise), each call's
// refusals naming the field, a target taken at the next cycle, jogs refused at a soft limit, the
// e-stop latched until cleared, the viewer limit, live JPEG streams and the status feed, and only
// the compiled-in files served.
#include "operator/console/console.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <thread>

#include "rig/recording_switch.h"
#include "rig/rig_controls.h"
#include "rt/monotonic_clock.h"
#include "tests/unit/operator/http_peer.h"
#include "tests/unit/rig/rig_bench.h"
#include "tests/unit/test_data.h"

// Last: it brings <resolv.h>, whose `_res` macro would rewrite Eigen's parameters of that name.
#include <httplib.h>

namespace rgbt::app {

// The tests reach the rooms the application assembles.
using namespace rig;
using namespace op;
namespace {

const std::string token = "test-token-0123456789";

ConsoleSettings test_settings() {
  ConsoleSettings s;
  s.port = ConsoleSettings::any_free_port;
  s.token = token;
  return s;
}

// A call's HTTP status; -1 when there was no answer (a test fails, not crashes).
int status_of(const httplib::Result& r) { return r ? r->status : -1; }

struct ConsoleBench {
  explicit ConsoleBench(const ConsoleSettings& settings = test_settings(),
                        const RigConfig& config = Bench::small())
      : bench(config),
        table(bench.sim.table()),
        console(settings, table, 160, 120),
        client("127.0.0.1", console.port()) {
    bench.loop->topic().subscribe(console.view());
    bench.loop->take_commands(&console.commands());
    console.figures_from(&bench.loop->figures());
    client.set_read_timeout(5, 0);
    // As the rig's commands do, before the first picture is encoded: OpenCV's own worker threads
    // would otherwise take the view's work, named and placed as the thread that first asked.
    drivers::convert_on_calling_thread();
  }
  std::vector<CycleRecord> cycles(int n) {
    std::vector<CycleRecord> records = bench.cycles(n);
    for (const CycleRecord& r : records) console.observe(r);
    return records;
  }
  httplib::Result post(const std::string& path, const std::string& body = "{}",
                       const std::string& with = token) {
    return client.Post(path, {{"Authorization", "Bearer " + with}}, body, "application/json");
  }
  nlohmann::json status() {
    const httplib::Result r = client.Get("/api/status", {{"Authorization", "Bearer " + token}});
    EXPECT_EQ(status_of(r), 200);
    return r ? nlohmann::json::parse(r->body) : nlohmann::json::object();
  }
  Bench bench;
  TurntableControl table;
  Console console;
  httplib::Client client;
};

// The status a view answers with, without reading on: a stream let through would never end.
int view_status(httplib::Client& client, const std::string& path) {
  int status = -1;
  client.Get(
      path,
      [&status](const httplib::Response& r) {
        status = r.status;
        return false;
      },
      [](const char*, std::size_t) { return false; });
  return status;
}

std::string error_of(const httplib::Result& r) {
  return r ? nlohmann::json::parse(r->body).value("error", std::string()) : "no answer";
}

const char* const state_changing_calls[] = {"/api/target",     "/api/track/stop", "/api/table/jog",
                                            "/api/table/stop", "/api/table/home", "/api/estop",
                                            "/api/estop/clear"};

TEST(Console, WithoutTheTokenNoCallChangesAnything) {
  ConsoleBench b;
  b.cycles(5);
  const std::string wrong = token.substr(0, token.size() - 1) + "X";  // differs in the last byte
  for (const char* path : state_changing_calls) {
    SCOPED_TRACE(path);
    const std::string body = R"({"band":"visible","box":[10,10,20,20],"direction":"right"})";
    EXPECT_EQ(status_of(b.client.Post(path, body, "application/json")), 401);
    EXPECT_EQ(status_of(b.post(path, body, wrong)), 401);
    EXPECT_EQ(status_of(b.post(path, body, "")), 401);
    // A token in the query is for views only: a call must carry it in its header.
    EXPECT_EQ(
        status_of(b.client.Post(std::string(path) + "?token=" + token, body, "application/json")),
        401);
  }
  const std::vector<CycleRecord> after = b.cycles(5);
  EXPECT_TRUE(after.back().tracked);
  EXPECT_FALSE(after.back().idle);
  EXPECT_NE(after.back().box.x, 10.0);
  EXPECT_NE(b.bench.sim.table().state(), drivers::TurntableState::fault);
}

TEST(Console, ReadingNeedsTheTokenUnlessTheConfigurationSaysNot) {
  ConsoleBench b;
  b.cycles(2);
  EXPECT_EQ(status_of(b.client.Get("/api/status")), 401);
  EXPECT_EQ(view_status(b.client, "/stream/visible"), 401);
  EXPECT_EQ(view_status(b.client, "/events"), 401);
  EXPECT_EQ(status_of(b.client.Get("/api/status?token=" + token)), 200);
  ConsoleSettings open = test_settings();
  open.read_only_without_token = true;
  ConsoleBench viewer(open);
  viewer.cycles(2);
  EXPECT_EQ(status_of(viewer.client.Get("/api/status")), 200);
  EXPECT_EQ(status_of(viewer.client.Post("/api/estop", "{}", "application/json")), 401);
}

TEST(Console, ARefusedTargetNamesWhatIsWrong) {
  ConsoleBench b;
  b.cycles(3);
  const std::pair<const char*, const char*> cases[] = {
      {"{", "/api/target: the body:1: column 2: invalid JSON"},
      {"[1,2]", "/api/target: the body: expected a JSON object"},
      {R"({"box":[1,1,10,10]})", "band: missing (visible or infrared)"},
      {R"({"band":"uv","box":[1,1,10,10]})", "band: \"uv\" is not visible or infrared"},
      {R"({"band":"visible"})", "box: missing"},
      {R"({"band":"visible","box":[1,1,10]})", "box: [1,1,10] is not [x, y, w, h], four numbers"},
      {R"({"band":"visible","box":[1,1,"w",10]})", "is not [x, y, w, h]"},
      {R"({"band":"infrared","box":[5,5,0,10]})", "box: [5,5,0,10] has no size"},
      {R"({"band":"visible","box":[5,5,10,-1]})", "has no size"},
      {R"({"band":"visible","box":[155,5,10,10]})",
       "box: [155,5,10,10] does not lie inside the 160x120 frame"},
      {R"({"band":"visible","box":[0,5,10,10]})", "does not lie inside"},
      {R"({"band":"visible","box":[5,115,10,10]})", "does not lie inside"},
  };
  for (const auto& [body, error] : cases) {
    SCOPED_TRACE(body);
    const httplib::Result r = b.post("/api/target", body);
    EXPECT_EQ(status_of(r), 400);
    EXPECT_NE(error_of(r).find(error), std::string::npos) << error_of(r);
  }
  EXPECT_NE(b.cycles(1).back().box.x, 5.0);  // still on the first target
}

TEST(Console, ATargetRestartsTrackingOnItsBoxAtTheNextCycle) {
  ConsoleBench b;
  b.cycles(5);
  EXPECT_EQ(status_of(b.post("/api/track/stop")), 200);
  const CycleRecord stopped = b.cycles(1).back();
  EXPECT_TRUE(stopped.idle);
  EXPECT_FALSE(stopped.tracked);
  EXPECT_EQ(b.status()["tracker"]["state"], "idle");
  EXPECT_EQ(status_of(b.post("/api/target", R"({"band":"infrared","box":[20,30,40,50]})")), 200);
  const CycleRecord next = b.cycles(1).back();
  EXPECT_TRUE(next.tracked);
  EXPECT_FALSE(next.idle);
  EXPECT_EQ(next.box.x, 20.0);
  EXPECT_EQ(next.box.y, 30.0);
  EXPECT_EQ(next.box.w, 40.0);
  EXPECT_EQ(next.box.h, 50.0);
  EXPECT_EQ(b.status()["tracker"]["box"], nlohmann::json({20, 30, 40, 50}));
}

TEST(Console, AJogPastASoftLimitIsRefused) {
  RigConfig config = Bench::small();
  config.turntable.soft_max_deg = 2.0;
  ConsoleBench b(test_settings(), config);
  b.cycles(2);
  EXPECT_EQ(status_of(b.post("/api/table/jog", R"({"direction":"up"})")), 400);
  EXPECT_NE(error_of(b.post("/api/table/jog", R"({"direction":"up"})"))
                .find("direction: \"up\" is not left or right"),
            std::string::npos);
  EXPECT_EQ(status_of(b.post("/api/table/jog", R"({"direction":"right"})")), 200);
  b.cycles(60);  // 2 s at 10 deg/s: braked onto the limit
  EXPECT_NEAR(b.bench.sim.table().angle_deg(), 2.0, 0.05);
  EXPECT_TRUE(b.cycles(1).back().idle);  // the operator's table, not the tracker's
  const httplib::Result further = b.post("/api/table/jog", R"({"direction":"right"})");
  EXPECT_EQ(status_of(further), 409);
  EXPECT_NE(error_of(further).find("its soft limit turntable.soft_max_deg"), std::string::npos)
      << error_of(further);
  EXPECT_EQ(status_of(b.post("/api/table/jog", R"({"direction":"left"})")), 200);
  b.cycles(10);
  EXPECT_LT(b.bench.sim.table().angle_deg(), 1.9);
  EXPECT_EQ(status_of(b.post("/api/table/stop")), 200);
  b.cycles(15);
  EXPECT_NEAR(b.bench.sim.table().rate_deg_s(), 0.0, 1e-9);
}

// A jog holds only while it is repeated, as the page does every 100 ms while its button is held:
// 300 ms after the last one the loop stops the table (a page closed with the button down, a
// dropped connection, a hidden tab).
TEST(Console, AJogStopsOnceNobodyRepeatsIt) {
  ConsoleBench b;
  b.cycles(5);
  const auto jog = [&b] { return status_of(b.post("/api/table/jog", R"({"direction":"right"})")); };
  ASSERT_EQ(jog(), 200);
  for (int k = 0; k < 6; ++k) {  // held for 600 ms: longer than the hold, so the repeats count
    b.cycles(3);
    std::this_thread::sleep_for(100ms);
    ASSERT_EQ(jog(), 200);
  }
  b.cycles(3);
  EXPECT_GT(b.bench.sim.table().rate_deg_s(), 0.0);
  const double turning_at = b.bench.sim.table().angle_deg();
  std::this_thread::sleep_for(400ms);  // let go: nothing more comes
  b.cycles(60);
  EXPECT_EQ(b.bench.sim.table().rate_deg_s(), 0.0);
  const double stopped_at = b.bench.sim.table().angle_deg();
  b.cycles(30);
  EXPECT_EQ(b.bench.sim.table().angle_deg(), stopped_at);
  EXPECT_GT(stopped_at, turning_at);  // it ramped down from where it was, not jumped back
}

TEST(Console, AnEStopLatchesLikeTheGpioLineUntilCleared) {
  ConsoleBench b;
  b.cycles(5);
  EXPECT_EQ(error_of(b.post("/api/estop/clear")), "/api/estop/clear: no e-stop is latched");
  // No cycle runs while it waits, so the simulated table's service never comes: the answer says
  // it is asked for and not yet latched, and the next service latches it.
  EXPECT_EQ(error_of(b.post("/api/estop")),
            "/api/estop: asked for, but the turntable's step thread has not latched it within "
            "100 ms; it latches at its next service");
  const std::vector<CycleRecord> held = b.cycles(30);
  EXPECT_STREQ(held.back().safety, "e-stop command");
  EXPECT_FALSE(b.bench.sim.simulator().gpio().level(drivers::GpioLine::enable));
  const nlohmann::json status = b.status();
  EXPECT_EQ(status["table"]["state"], "e-stop");
  EXPECT_EQ(status["hold"], "e-stop command");
  EXPECT_EQ(status_of(b.post("/api/table/jog", R"({"direction":"left"})")), 409);
  EXPECT_EQ(status_of(b.post("/api/table/home")), 409);
  EXPECT_EQ(b.bench.sim.table().state(), drivers::TurntableState::fault);  // still latched
  EXPECT_EQ(status_of(b.post("/api/estop/clear")), 200);
  const std::vector<CycleRecord> cleared = b.cycles(3);
  EXPECT_STREQ(cleared.back().safety, "");
  EXPECT_TRUE(b.bench.sim.simulator().gpio().level(drivers::GpioLine::enable));
  EXPECT_NE(b.status()["table"]["state"], "e-stop");
}

// Before the front door, strangers' connections held the request threads: with a hundred idle
// ones the e-stop answered after 59 s, and twelve sending a byte a second kept it off for as long
// as they liked. Now it is answered at once, and only once latched: a clear sent straight after
// finds it latched.
TEST(Console, AnEStopLatchesAheadOfIdleAndTricklingStrangers) {
  ConsoleBench b;
  b.cycles(5);
  std::atomic<bool> running{true};
  std::thread loop([&] {  // the loop's cycles serve the simulated table meanwhile
    while (running.load()) {
      b.cycles(1);
      std::this_thread::sleep_for(1ms);
    }
  });
  std::vector<std::unique_ptr<Peer>> idle;
  for (int k = 0; k < 100; ++k) idle.push_back(std::make_unique<Peer>(b.console.port()));
  std::vector<std::unique_ptr<Peer>> trickling;
  for (int k = 0; k < 12; ++k) trickling.push_back(std::make_unique<Peer>(b.console.port()));
  std::thread trickle([&] {
    for (const char c : std::string("POST /api/estop/clear HTTP/1.1\r\n")) {
      for (const std::unique_ptr<Peer>& peer : trickling) peer->send(std::string(1, c));
      std::this_thread::sleep_for(1s);
      if (!running.load()) return;
    }
  });
  std::this_thread::sleep_for(500ms);
  const std::int64_t asked = rt::monotonic_ns();
  const httplib::Result latched = b.post("/api/estop");
  const double waited_ms = static_cast<double>(rt::monotonic_ns() - asked) / 1e6;
  EXPECT_EQ(status_of(latched), 200);  // before the door: no answer within the client's 5 s
  if (latched) {
    EXPECT_EQ(nlohmann::json::parse(latched->body)["estop"], "latched");
  }
  EXPECT_EQ(b.bench.sim.table().state(), drivers::TurntableState::fault);
  EXPECT_EQ(status_of(b.post("/api/estop/clear")), 200);
  EXPECT_LT(waited_ms, 2000.0);  // the bound itself is the benchmark's (docs/console.md)
  running.store(false);
  trickle.join();
  loop.join();
}

TEST(Console, RecordsANamedSessionUnderItsRootWhileTheLoopRuns) {
  ConsoleBench b;
  b.cycles(3);
  EXPECT_EQ(error_of(b.post("/api/record/start", R"({"name":"walk-01"})")),
            "/api/record/start: recording needs console.record_root in the configuration");
  const std::filesystem::path root = test::scratch_folder() / "sessions";
  SessionOptions flat_out;
  flat_out.wait_for_disk = true;  // the virtual clock outruns any disk
  RecordingSwitch recording(b.bench.visible, b.bench.thermal, flat_out, root);
  b.console.record_with(&recording);
  b.bench.loop->topic().subscribe(recording);
  for (const char* bad : {"{}", R"({"name":"../escape"})", R"({"name":".hidden"})",
                          R"({"name":"a/b"})", R"({"name":7})"}) {
    SCOPED_TRACE(bad);
    const httplib::Result r = b.post("/api/record/start", bad);
    EXPECT_EQ(status_of(r), 400);
    EXPECT_NE(error_of(r).find("/api/record/start: name: "), std::string::npos) << error_of(r);
  }
  EXPECT_EQ(status_of(b.post("/api/record/start", R"({"name":"walk-01"})")), 200);
  EXPECT_NE(error_of(b.post("/api/record/start", R"({"name":"walk-02"})"))
                .find("a session is being recorded already: walk-01"),
            std::string::npos);
  b.cycles(30);
  EXPECT_EQ(b.status()["recording"]["active"], true);
  const httplib::Result stopped = b.post("/api/record/stop");
  ASSERT_EQ(status_of(stopped), 200);
  const nlohmann::json done = nlohmann::json::parse(stopped->body);
  EXPECT_EQ(done["written"], 30);
  EXPECT_EQ(done["dropped"], 0);
  EXPECT_GT(done["disk_free_bytes"].get<double>(), 0.0);
  EXPECT_TRUE(std::filesystem::exists(root / "walk-01" / "session.yaml"));
  std::ifstream boxes(root / "walk-01" / "visible.txt");
  EXPECT_EQ(std::count(std::istreambuf_iterator<char>(boxes), {}, '\n'), 30);
  EXPECT_EQ(b.status()["recording"]["active"], false);
  EXPECT_EQ(error_of(b.post("/api/record/stop")), "/api/record/stop: no session is being recorded");
  const httplib::Result again = b.post("/api/record/start", R"({"name":"walk-01"})");
  EXPECT_EQ(status_of(again), 409);
  EXPECT_NE(error_of(again).find("the session already exists"), std::string::npos);
  b.cycles(3);  // the switch stays on the loop with nothing recording
}

// The JPEG parts of a multipart stream's bytes.
std::vector<std::string> jpegs_in(const std::string& bytes) {
  std::vector<std::string> parts;
  const std::string length = "Content-Length: ";
  for (std::size_t at = bytes.find(length); at != std::string::npos;
       at = bytes.find(length, at + 1)) {
    const std::size_t size = std::stoul(bytes.substr(at + length.size()));
    const std::size_t from = bytes.find("\r\n\r\n", at) + 4;
    if (from + size > bytes.size()) break;
    parts.push_back(bytes.substr(from, size));
  }
  return parts;
}

TEST(Console, StreamsCarryFreshJpegsToAtMostMaxViewers) {
  ConsoleSettings one = test_settings();
  one.max_viewers = 1;
  one.view_fps = 30;
  ConsoleBench b(one);
  std::string bytes;
  std::string content_type;
  std::atomic<bool> watched{false};
  std::thread viewer([&] {
    httplib::Client c("127.0.0.1", b.console.port());
    c.Get(
        "/stream/blend?token=" + token,
        [&](const httplib::Response& r) {
          content_type = r.get_header_value("Content-Type");
          return true;
        },
        [&](const char* data, std::size_t n) {
          bytes.append(data, n);
          return jpegs_in(bytes).size() < 4;
        });
    watched = true;
  });
  for (int k = 0; k < 3000 && !watched; ++k) {
    b.cycles(1);
    if (k == 10) {
      EXPECT_EQ(view_status(b.client, "/stream/visible?token=" + token), 503);
      EXPECT_EQ(view_status(b.client, "/events?token=" + token), 503);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  viewer.join();
  EXPECT_EQ(content_type, "multipart/x-mixed-replace; boundary=rgbtframe");
  const std::vector<std::string> parts = jpegs_in(bytes);
  ASSERT_GE(parts.size(), 4u);
  for (const std::string& jpeg : parts) EXPECT_EQ(jpeg.substr(0, 2), "\xff\xd8");
  EXPECT_NE(parts[2], parts[3]);  // the scene moved between two views
  for (int k = 0; k < 100 && b.status()["viewers"] != 0; ++k)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(b.status()["viewers"], 0);  // the place is free again
}

TEST(Console, TheEventFeedCarriesTheStatus) {
  ConsoleBench b;
  b.cycles(40);
  std::string bytes;
  b.client.Get("/events", {{"Authorization", "Bearer " + token}},
               [&](const char* data, std::size_t n) {
                 bytes.append(data, n);
                 return bytes.find("\n\n") == std::string::npos;
               });
  ASSERT_EQ(bytes.rfind("event: status\ndata: ", 0), 0u) << bytes;
  const nlohmann::json status = nlohmann::json::parse(bytes.substr(20, bytes.find("\n\n") - 20));
  EXPECT_NEAR(status["loop_hz"].get<double>(), 30.0, 0.1);
  EXPECT_EQ(status["tracker"]["state"], "tracking");
  for (const char* key :
       {"lateness_us", "compute_us", "misses", "drops", "unpaired", "table", "alignment", "hold"})
    EXPECT_TRUE(status.contains(key)) << key;
}

TEST(Console, ServesOnlyTheCompiledInFiles) {
  ConsoleBench b;
  const httplib::Result page = b.client.Get("/");
  ASSERT_EQ(status_of(page), 200);
  EXPECT_NE(page->body.find("<title>rgbt-rig console</title>"), std::string::npos);
  const httplib::Result script = b.client.Get("/console.js");
  ASSERT_EQ(status_of(script), 200);
  EXPECT_EQ(script->get_header_value("Content-Type"), "text/javascript; charset=utf-8");
  for (const char* path :
       {"/index.html", "/../CMakeLists.txt", "/%2e%2e/CMakeLists.txt",
        "/app/console/assets/index.html", "/etc/passwd", "/console.js/../../README.md"}) {
    SCOPED_TRACE(path);
    EXPECT_EQ(status_of(b.client.Get(path)), 404);
  }
}

TEST(Console, BoundsBodiesAndHeaders) {
  ConsoleBench b;
  EXPECT_EQ(status_of(b.post("/api/target", std::string(10'000, ' '))), 413);
  httplib::Headers many{{"Authorization", "Bearer " + token}};
  for (int k = 0; k < 100; ++k) many.emplace("X-Padding-" + std::to_string(k), "x");
  EXPECT_EQ(status_of(b.client.Get("/api/status", many)), 431);
}

TEST(Console, ATokenIsGeneratedOwnerOnlyWhenNoneIsConfigured) {
  ConsoleSettings s;
  s.token_file = (test::scratch_folder() / "console.token").string();
  std::string where;
  const std::string made = console_token(s, 8080, where);
  EXPECT_EQ(where, s.token_file);
  EXPECT_EQ(made.size(), 32u);
  struct stat info {};
  ASSERT_EQ(::stat(s.token_file.c_str(), &info), 0);
  EXPECT_EQ(info.st_mode & 0777, 0600u);
  std::string line;
  std::getline(std::ifstream(s.token_file) >> std::ws, line);
  EXPECT_EQ(line, made);
  EXPECT_EQ(console_token(s, 8080, where), made);  // kept across restarts
  ::chmod(s.token_file.c_str(), 0644);
  EXPECT_THROW(console_token(s, 8080, where), std::runtime_error);
  ConsoleSettings generated;
  EXPECT_NE(console_token(generated, 1, where), console_token(generated, 1, where));
}

TEST(Console, TokensCompareWhole) {
  EXPECT_TRUE(same_token(token, token));
  EXPECT_FALSE(same_token(token, token + "x"));
  EXPECT_FALSE(same_token(token, token.substr(0, 5)));
  EXPECT_FALSE(same_token(token, "X" + token.substr(1)));
  EXPECT_FALSE(same_token("", token));
}

TEST(ConsoleSettings, TheListenAddressIsAddrColonPort) {
  ConsoleSettings s;
  parse_listen("0.0.0.0:8080", s);
  EXPECT_EQ(s.address, "0.0.0.0");
  EXPECT_EQ(s.port, 8080);
  parse_listen("127.0.0.1:0", s);
  EXPECT_EQ(s.port, ConsoleSettings::any_free_port);
  parse_listen("[::1]:8080", s);
  EXPECT_EQ(s.address, "::1");
  for (const char* bad : {"8080", ":8080", "localhost:http", "127.0.0.1:70000",
                          "1.2.3.4:", "127.0.0.1.1:8080", "rig.local:8080"})
    EXPECT_THROW(parse_listen(bad, s), std::invalid_argument) << bad;
}

// Field `n` of a thread's /proc stat file, a number (19: the niceness).
int stat_field(const std::filesystem::path& stat_file, int n) {
  std::ifstream stat(stat_file);
  std::string field;
  std::getline(stat, field, ')');  // the name may hold spaces; the fields after it do not
  for (int k = 3; k <= n; ++k) stat >> field;
  return std::stoi(field);
}

// What /proc/self/task says of each thread whose name starts with "console-": its niceness and
// the CPUs it may run on.
struct ConsoleThread {
  std::string name;
  int nice = 0;
  std::string cpus;
};

std::vector<ConsoleThread> console_threads() {
  std::vector<ConsoleThread> found;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task")) {
    ConsoleThread t;
    std::getline(std::ifstream(task.path() / "comm"), t.name);
    if (t.name.rfind("console-", 0) != 0) continue;
    t.nice = stat_field(task.path() / "stat", 19);
    std::ifstream status(task.path() / "status");
    for (std::string line; std::getline(status, line);)
      if (line.rfind("Cpus_allowed_list:", 0) == 0)
        t.cpus = line.substr(line.find_last_of("\t ") + 1);
    found.push_back(t);
  }
  return found;
}

// The loop's CPU is kept for the loop: the console's threads run where console.cpu says, and
// give way on a busy CPU.
TEST(Console, ItsThreadsRunOnTheirOwnCpuAndGiveWayToTheLoop) {
  ConsoleSettings settings = test_settings();
  settings.cpu = 0;
  ConsoleBench b(settings);
  b.status();  // the request threads are up
  const std::set<std::string> roles{"console-door", "console-http", "console-view"};
  std::vector<ConsoleThread> threads;
  std::set<std::string> names;
  for (int wait = 0; wait < 200 && names != roles; ++wait) {  // the threads name themselves last
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    threads = console_threads();
    names.clear();
    for (const ConsoleThread& t : threads) names.insert(t.name);
  }
  for (const ConsoleThread& t : threads) {
    // The encoder takes the least share, the request threads more, and the front door, which
    // answers the e-stop, the most.
    EXPECT_EQ(t.nice, t.name == "console-view" ? 19 : t.name == "console-door" ? 5 : 10) << t.name;
    EXPECT_EQ(t.cpus, "0") << t.name;
  }
  EXPECT_EQ(names, roles);
  EXPECT_GE(threads.size(), 4u);  // the encoder, the door, the listener and its request threads
  // The thread that made the console, as the loop's does, keeps its own.
  EXPECT_EQ(stat_field("/proc/thread-self/stat", 19), 0);
}

}  // namespace
}  // namespace rgbt::app
