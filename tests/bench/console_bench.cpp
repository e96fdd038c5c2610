// The rig loop's timing with the operator's console streaming to four viewers against none, in
// one run: the simulated rig in real time as `rgbt-rig run` builds it (640×480, SGT, 30 Hz),
// the figures its summary reports as counters, for the ratio in docs/figures.md.
#include <benchmark/benchmark.h>

#include <atomic>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "app/rig_config.h"
#include "app/rig_console.h"
#include "operator/console/console.h"
#include "rig/loop_runner.h"
#include "rig/rig_controls.h"
#include "rig/simulated_rig.h"
#include "rt/rt_setup.h"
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

}  // namespace
}  // namespace rgbt::app
