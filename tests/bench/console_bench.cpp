// The rig loop's timing with the operator's console streaming to four viewers against none, in
// one run: the simulated rig in real time as `rgbt-rig run` builds it (640×480, SGT, 30 Hz),
// the figures its summary reports as counters, for the ratio in docs/figures.md. And the e-stop's
// latency, from the call to its latched answer, with strangers' connections held open.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "app/rig_config.h"
#include "app/rig_console.h"
#include "drivers/gpio/fake_gpio.h"
#include "drivers/turntable/turntable.h"
#include "operator/console/console.h"
#include "rig/loop_runner.h"
#include "rig/rig_controls.h"
#include "rig/simulated_rig.h"
#include "rt/monotonic_clock.h"
#include "rt/rt_setup.h"
#include "tests/unit/operator/http_peer.h"
#include "tracker/registry.h"

// Last: it brings <resolv.h>, whose `_res` macro would rewrite Eigen's parameters of that name.
#include <httplib.h>

namespace rgbt::app {

// The tests reach the rooms the application assembles.
using namespace rig;
using namespace op;
namespace {

const std::string viewer_token = "console-benchmark-token";
const char* const viewer_streams[] = {"/stream/visible", "/stream/infrared", "/stream/blend",
                                      "/stream/visible"};

// A browser's <img> on one stream: reads until told to stop, counting the bytes it was sent.
// On `cpu` (-1: any): a browser's machine is not the rig, and the rig takes the network's
// interrupts off the loop's CPU, so with the loop pinned its stand-in stays off the loop's CPU.
class Viewer {
 public:
  Viewer(int port, const char* stream, int cpu) {
    thread_ = std::thread([this, port, stream, cpu] {
      rt::RtRequest placed;
      placed.cpu = cpu;
      rt::apply_rt(placed);
      httplib::Client client("127.0.0.1", port);
      client.Get(std::string(stream) + "?token=" + viewer_token,
                 [this](const char*, std::size_t n) {
                   bytes_.fetch_add(n);
                   return !done_.load();
                 });
    });
  }
  ~Viewer() {
    done_ = true;
    thread_.join();
  }
  Viewer(const Viewer&) = delete;
  Viewer& operator=(const Viewer&) = delete;
  std::size_t bytes() const { return bytes_.load(); }

 private:
  std::atomic<std::size_t> bytes_{0};
  std::atomic<bool> done_{false};
  std::thread thread_;
};

// The real-time set-up config/rig.yaml ships, read from it: the loop, the capture threads and the
// table's steps under SCHED_FIFO, the loop on the second CPU and the console's threads on the
// first. Memory stays unlocked: the benchmark measures the schedule, not paging.
void deployed_rt(RigConfig& config) {
  const RigConfig deployed = load_rig_config(RGBT_SOURCE_DIR "/config/rig.yaml");
  config.rt = deployed.rt;
  config.rt.lock_memory = false;
  config.capture_rt = deployed.capture_rt;
  config.step_rt = deployed.step_rt;
  config.console.cpu = deployed.console.cpu;
}

// Why this process may not run threads under SCHED_FIFO; empty when it may.
std::string fifo_refusal() {
  std::vector<std::string> warnings;
  std::thread probe([&warnings] {
    rt::RtRequest fifo;
    fifo.fifo_priority = 1;
    warnings = rt::apply_rt(fifo);
  });
  probe.join();
  return warnings.empty() ? std::string() : warnings.front();
}

// Five seconds of the loop (150 cycles) per repetition, with state.range(0) viewers, as the
// simulated rig runs by default (range(1) 0) or with the deployed rig's priorities (1).
void BM_RigLoopWithConsoleViewers(benchmark::State& state) {
  RigConfig config = default_rig_config();
  if (state.range(1) == 1) {
    if (const std::string refused = fifo_refusal(); !refused.empty())
      return state.SkipWithError(refused.c_str());
    deployed_rt(config);
  }
  SimulatedRig sim(rt::monotonic_clock(), config);
  CaptureThread visible(sim.ccd(), CaptureBand::visible, config.thermal_mapping);
  CaptureThread thermal(sim.thermal(), CaptureBand::thermal, config.thermal_mapping);
  const std::unique_ptr<Tracker> tracker = make_tracker(config.tracker);
  drivers::ServoConfig servo_config = config.servo;
  servo_config.focal_px = sim.ccd().focal_px();
  drivers::AxisServo servo(servo_config);
  drivers::convert_on_calling_thread();
  sim.ccd().start();
  sim.thermal().start();
  sim.home();
  RigLoop loop(sim.simulator(), visible, thermal, *tracker, sim.table(), servo, config.loop);
  ConsoleSettings settings = config.console;
  settings.port = ConsoleSettings::any_free_port;
  settings.token = viewer_token;
  TurntableControl table(sim.table());
  Console console(settings, table, config.sim.width, config.sim.height);
  LoopRun drive;
  drive.cycles = 150;
  drive.rt = config.rt;
  drive.capture_rt = config.capture_rt;
  drive.on_record = attach_console(console, loop);
  std::vector<std::unique_ptr<Viewer>> viewers;
  for (int k = 0; k < state.range(0); ++k)
    viewers.push_back(
        std::make_unique<Viewer>(console.port(), viewer_streams[k], config.console.cpu));
  LoopFigures figures;
  for (auto _ : state) {
    const LoopReport report =
        drive_loop(loop, visible, thermal, sim.table(), sim.simulator(), drive);
    figures = report.figures(loop);
  }
  std::size_t bytes = 0;
  for (const auto& v : viewers) bytes += v->bytes();
  if (state.range(0) > 0 && bytes == 0) state.SkipWithError("no viewer was sent a picture");
  state.counters["lateness_p99_us"] = figures.lateness_us[1];
  state.counters["compute_p99_us"] = figures.compute_us[1];
  state.counters["compute_p50_us"] = figures.compute_us[0];
  state.counters["misses"] = static_cast<double>(figures.misses);
  state.counters["view_MB_s"] = static_cast<double>(bytes) / 1e6 / figures.seconds;
}
BENCHMARK(BM_RigLoopWithConsoleViewers)
    ->ArgNames({"viewers", "fifo"})
    ->ArgsProduct({{0, 4}, {0, 1}})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

// Strangers on the console's port: `idle` connections that send nothing and `trickling` ones
// that send a request's head a byte a second, as the attack on the console's e-stop did. Each one
// the console closes is opened again at once, so that as many are there all the time.
class Strangers {
 public:
  Strangers(int port, int idle, int trickling) : port_(port) {
    for (int k = 0; k < idle; ++k) idle_.push_back(std::make_unique<Peer>(port));
    for (int k = 0; k < trickling; ++k) trickling_.push_back(std::make_unique<Peer>(port));
    thread_ = std::thread([this] {
      const std::string head = "POST /api/estop/clear HTTP/1.1\r\nHost: rig\r\n";
      for (std::uint64_t tick = 0; !done_.load(); ++tick) {  // every 10 ms
        reopen(idle_);
        reopen(trickling_);
        if (tick % 100 == 0)
          for (const std::unique_ptr<Peer>& peer : trickling_)
            peer->send(head.substr((tick / 100) % head.size(), 1));
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    });
  }
  ~Strangers() {
    done_ = true;
    thread_.join();
  }
  Strangers(const Strangers&) = delete;
  Strangers& operator=(const Strangers&) = delete;
  std::uint64_t reopened() const { return reopened_.load(); }

 private:
  void reopen(std::vector<std::unique_ptr<Peer>>& peers) {
    for (std::unique_ptr<Peer>& peer : peers) {
      if (!peer->closed_within(std::chrono::milliseconds(0))) continue;
      peer = std::make_unique<Peer>(port_);
      reopened_.fetch_add(1);
    }
  }

  int port_;
  std::vector<std::unique_ptr<Peer>> idle_;
  std::vector<std::unique_ptr<Peer>> trickling_;
  std::atomic<bool> done_{false};
  std::atomic<std::uint64_t> reopened_{0};
  std::thread thread_;
};

// The e-stop from the operator's POST on a new connection to its answer, which comes once the
// table's step thread has latched it, with range(0) idle and range(1) trickling strangers
// connected. The table is the real driver on the fake GPIO lines, stepped by its own thread;
// the latch is cleared between e-stops, off the clock. Median and worst as counters, in ms.
void BM_EStopLatencyAmongStrangers(benchmark::State& state) {
  drivers::FakeGpioLines lines(rt::monotonic_clock());
  drivers::Turntable turntable(drivers::TurntableMechanics{}, lines);
  turntable.start_thread(rt::monotonic_clock());
  turntable.enable();
  TurntableControl table(turntable);
  ConsoleSettings settings;
  settings.port = ConsoleSettings::any_free_port;
  settings.token = viewer_token;
  Console console(settings, table, 640, 480);
  const Strangers strangers(console.port(), static_cast<int>(state.range(0)),
                            static_cast<int>(state.range(1)));
  std::this_thread::sleep_for(std::chrono::seconds(3));  // the tricklers well under way
  const httplib::Headers with_token{{"Authorization", "Bearer " + viewer_token}};
  std::vector<double> latencies_ms;
  for (auto _ : state) {
    httplib::Client client("127.0.0.1", console.port());
    client.set_read_timeout(300, 0);
    const std::int64_t asked = rt::monotonic_ns();
    const httplib::Result latched = client.Post("/api/estop", with_token, "{}", "application/json");
    const double ms = static_cast<double>(rt::monotonic_ns() - asked) / 1e6;
    state.SetIterationTime(ms / 1e3);
    latencies_ms.push_back(ms);
    if (!latched || latched->status != 200 || !table.status().held) {
      const std::string why = "the e-stop was not answered latched: " +
                              (latched ? std::to_string(latched->status) + " " + latched->body
                                       : httplib::to_string(latched.error()));
      return state.SkipWithError(why.c_str());
    }
    client.Post("/api/estop/clear", with_token, "{}", "application/json");
    while (table.status().held) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    turntable.enable();
  }
  std::sort(latencies_ms.begin(), latencies_ms.end());
  state.counters["median_ms"] = latencies_ms[latencies_ms.size() / 2];
  state.counters["worst_ms"] = latencies_ms.back();
  state.counters["strangers_reopened"] = static_cast<double>(strangers.reopened());
  turntable.stop_thread();
}
BENCHMARK(BM_EStopLatencyAmongStrangers)
    ->ArgNames({"idle", "trickling"})
    ->Args({0, 0})
    ->Args({100, 12})
    ->Iterations(40)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rgbt::app
