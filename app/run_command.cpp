// `rgbt-rig run` and `rgbt-rig capture`: the rig loop on the simulated rig (the embedded
// default), in real time or on a virtual clock, with a status line each second, a summary on
// exit and --stats JSON; `capture` also records the session.
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "app/loop_runner.h"
#include "app/session_recorder.h"
#include "app/simulated_rig.h"
#include "tracker/registry.h"

namespace rgbt::app {
namespace {

struct RunOptions {
  double seconds = 10.0;
  std::uint64_t cycles = 0;
  std::string stats;
  bool virtual_clock = false;
  std::string tracker = "sgt";
  int width = 640;
  int height = 480;
  rt::RtRequest rt;
  SessionOptions session;  // capture only
};

// What `capture` keeps in session.yaml about the run it recorded.
std::string described(const RunOptions& o) {
  return "source: simulated rig (embedded default scenario)\ntracker: " + o.tracker +
         "\nsize: " + std::to_string(o.width) + "x" + std::to_string(o.height) +
         "\nclock: " + (o.virtual_clock ? "virtual" : "real time") + "\n";
}

void run(const RunOptions& options, bool recording) {
  rt::VirtualClock virtual_clock(1'000'000'000);
  rt::Clock& clock =
      options.virtual_clock ? static_cast<rt::Clock&>(virtual_clock) : rt::monotonic_clock();
  SimulatedRig sim(clock, options.width, options.height);
  sim.home();
  CaptureThread visible(sim.ccd(), CaptureBand::visible);
  CaptureThread thermal(sim.thermal(), CaptureBand::thermal);
  const std::unique_ptr<Tracker> tracker = make_tracker(options.tracker);
  drivers::ServoConfig servo_config;
  servo_config.focal_px = sim.ccd().focal_px();
  drivers::AxisServo servo(servo_config);
  drivers::convert_on_calling_thread();
  const RigLoopConfig config;
  sim.ccd().start();
  sim.thermal().start();
  RigLoop loop(sim.rig(), visible, thermal, *tracker, sim.table(), servo, config);
  std::unique_ptr<SessionRecorder> recorder;
  if (recording) {
    SessionOptions session = options.session;
    session.configuration = described(options);
    recorder = std::make_unique<SessionRecorder>(session, visible, thermal);
  }
  LoopRun drive;
  drive.virtual_clock = options.virtual_clock;
  drive.cycles = options.cycles > 0
                     ? options.cycles
                     : static_cast<std::uint64_t>(options.seconds * 1e9 /
                                                  static_cast<double>(config.period_ns));
  drive.rt = options.rt;
  drive.recorder = recorder.get();
  const LoopReport report = drive_loop(loop, visible, thermal, sim.table(), clock, drive);
  if (recorder) {
    recorder->finish();
    std::cout << "recorded " << recorder->written() << " pairs to "
              << options.session.folder.string() << "; dropped " << recorder->dropped()
              << " the disk could not keep up with\n";
    if (!recorder->failure().empty())
      std::cout << "recording stopped: " << recorder->failure() << "\n";
  }
  const std::uint64_t camera_drops = sim.ccd().counters().dropped +
                                     sim.thermal().counters().dropped + visible.dropped_no_slot() +
                                     thermal.dropped_no_slot();
  const LoopFigures figures = report.figures(loop, camera_drops);
  std::cout << "simulated rig, " << options.tracker << ", " << options.width << "x"
            << options.height << (options.virtual_clock ? ", virtual clock\n" : ", real time\n")
            << summary_text(figures);
  if (!options.stats.empty()) write_stats_json(options.stats, figures);
}

// The options `run` and `capture` share.
void add_loop_options(CLI::App* command, RunOptions& options) {
  command->add_option("--seconds", options.seconds, "How long to run")->capture_default_str();
  command->add_option("--cycles", options.cycles, "Run this many cycles instead");
  command->add_option("--stats", options.stats, "Write the summary as JSON to this file");
  command->add_flag("--virtual-clock", options.virtual_clock,
                    "Run on a virtual clock: as fast as the machine allows, deterministic");
  command->add_option("--tracker", options.tracker, "Tracker to run")->capture_default_str();
  command->add_option("--width", options.width, "Simulated cameras' width")->capture_default_str();
  command->add_option("--height", options.height, "Simulated cameras' height")
      ->capture_default_str();
  command->add_option("--rt-priority", options.rt.fifo_priority,
                      "SCHED_FIFO priority for the loop thread (0: none)");
  command->add_flag("--lock-memory", options.rt.lock_memory, "mlockall the process");
  command->add_option("--cpu", options.rt.cpu, "Pin the loop thread to this CPU");
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto options = std::make_shared<RunOptions>();
  CLI::App* run_command = app.add_subcommand(
      "run", "Run the rig loop; with no configuration, on the embedded simulated rig");
  add_loop_options(run_command, *options);
  run_command->callback([options] { run(*options, false); });
  CLI::App* capture = app.add_subcommand(
      "capture",
      "Run the rig loop and record the session in the RGBT234 layout (docs/sessions.md)");
  add_loop_options(capture, *options);
  capture->add_option("--out", options->session.folder, "The session folder")->required();
  capture->add_flag("--append", options->session.append, "Add to an existing session");
  capture->callback([options] { run(*options, true); });
}

}  // namespace rgbt::app
