// `rgbt-rig run`, `capture` and `config --check`: the rig loop on the simulated rig (the
// default) or the hardware a configuration names, in real time or (simulated) on a virtual
// clock, with a status line each second, a summary on exit and --stats JSON; `capture` also
// records the session.
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>

#include "app/commands.h"
#include "app/rig_config.h"
#include "app/rig_console.h"
#include "base/json.h"
#include "calibration/calibration_file.h"
#include "operator/console/console.h"
#include "rig/hardware_rig.h"
#include "rig/recording_switch.h"
#include "rig/rig_alignment.h"
#include "rig/rig_controls.h"
#include "rig/rig_pipeline.h"
#include "rig/session_recorder.h"
#include "rig/simulated_rig.h"
#include "tracker/registry.h"

namespace rgbt::app {

using calibration::load_calibration;
using op::Console;
using op::parse_listen;
using rig::HardwareRig;
using rig::LoopFigures;
using rig::LoopReport;
using rig::LoopRun;
using rig::RecordingSwitch;
using rig::Rig;
using rig::RigLoop;
using rig::RigPipeline;
using rig::SessionOptions;
using rig::SessionRecorder;
using rig::SimulatedRig;
using rig::StartupCheck;
using rig::summary_text;
using rig::write_stats_json;

namespace {

// --seconds as whole cycles of the loop. A time under one cycle would round to 0, which means
// "until stopped": it is refused rather than run for ever.
std::uint64_t cycles_in(double seconds, const rig::RigLoopConfig& loop) {
  const auto cycles =
      static_cast<std::uint64_t>(seconds * 1e9 / static_cast<double>(loop.period_ns));
  if (seconds > 0 && cycles == 0)
    throw std::invalid_argument("--seconds " + base::json_number(seconds) +
                                " is under one cycle of the loop (" +
                                base::json_number(static_cast<double>(loop.period_ns) / 1e6) +
                                " ms); 0 runs until stopped");
  return cycles;
}

struct RunOptions {
  std::string config_file;
  double seconds = 10.0;
  std::uint64_t cycles = 0;
  std::string stats;
  bool virtual_clock = false;
  std::string tracker;  // empty: the configuration's
  int width = 0;        // 0: the configuration's (simulated cameras)
  int height = 0;
  rt::RtRequest rt;
  SessionOptions session;  // capture only
  StartupCheck check;
  std::string console;  // ADDR:PORT; empty: the configuration's console section
};

// The configuration in force: the file's (or the defaults), then what the command line says;
// every check `run` makes before it starts anything, and so all that `config --check` makes.
RigConfig configuration(const RunOptions& o) {
  RigConfig c = o.config_file.empty() ? default_rig_config() : load_rig_config(o.config_file);
  if (!o.tracker.empty()) {
    check_tracker_name(o.tracker);
    c.tracker = o.tracker;
  }
  if (o.width > 0) c.sim.width = o.width;
  if (o.height > 0) c.sim.height = o.height;
  if (o.rt.fifo_priority > 0) c.rt.fifo_priority = o.rt.fifo_priority;
  if (o.rt.lock_memory) c.rt.lock_memory = true;
  if (o.rt.cpu >= 0) c.rt.cpu = o.rt.cpu;
  if (!o.console.empty()) parse_listen(o.console, c.console);
  if (c.text.empty()) c.text = "# the embedded defaults (rig: sim)\n";
  return c;
}

// The loop on `rig`, with the console, the recorder and the report around it.
void run_loop(const RunOptions& options, const RigConfig& config, Rig& rig, bool recording) {
  StartupCheck check = options.check;
  check.config_file = options.config_file;
  RigPipeline pipeline(rig, config, config.loop, &check);
  RigLoop& loop = pipeline.loop();
  const drivers::CameraConfig ccd = rig.ccd().granted();
  // The hardware rig without a start box waits for the operator's target.
  if (!config.simulated && config.start_box.w > 0) loop.start_from(config.start_box);
  if (!config.simulated && config.start_box.w <= 0) loop.start_idle();
  // A session's options with what this run is set up with: its configuration and calibration.
  const auto in_force = [&](SessionOptions session) {
    session.configuration = config.text;
    session.calibration = pipeline.alignment().session_yaml;
    session.wait_for_disk = options.virtual_clock;
    return session;
  };
  rig::TurntableControl table_control(rig.table());
  std::unique_ptr<RecordingSwitch> recording_switch;  // the console's sessions, when not capturing
  std::unique_ptr<Console> console;
  if (config.console.enabled()) {
    console = std::make_unique<Console>(config.console, table_control, ccd.width, ccd.height);
    if (!recording && !config.console.record_root.empty()) {
      recording_switch = std::make_unique<RecordingSwitch>(
          pipeline.visible(), pipeline.thermal(), in_force({}), config.console.record_root);
      console->record_with(recording_switch.get());
    }
    std::cout << "console: " << console->url() << " (token: " << console->token_where() << ")"
              << std::endl;
  }
  std::unique_ptr<SessionRecorder> recorder;
  if (recording) {
    recorder = std::make_unique<SessionRecorder>(in_force(options.session), pipeline.visible(),
                                                 pipeline.thermal());
  }
  LoopRun drive;
  drive.virtual_clock = options.virtual_clock;
  drive.cycles = options.cycles > 0 ? options.cycles : cycles_in(options.seconds, config.loop);
  drive.rt = config.rt;
  drive.capture_rt = config.capture_rt;
  drive.recorder = recorder.get();
  drive.recording = recording_switch.get();
  if (console) drive.on_record = attach_console(*console, loop);
  const LoopReport report = pipeline.drive(drive);
  if (recorder) {
    recorder->finish();
    std::cout << "recorded " << recorder->written() << " pairs to "
              << options.session.folder.string() << "; dropped " << recorder->dropped()
              << " the disk could not keep up with\n";
    if (!recorder->failure().empty())
      std::cout << "recording stopped: " << recorder->failure() << "\n";
  }
  const LoopFigures figures = report.figures(loop);
  std::cout << (config.simulated ? "simulated rig, " : "rig, ") << config.tracker << ", "
            << ccd.width << "x" << ccd.height
            << (options.virtual_clock ? ", virtual clock\n" : ", real time\n")
            << summary_text(figures);
  if (rig.table().state() == drivers::TurntableState::fault)
    std::cout << "turntable stopped: " << rig.table().stop_reason() << " (latched until reset)\n";
  if (!options.stats.empty()) write_stats_json(options.stats, figures);
  if (recorder && !recorder->failure().empty())
    throw std::runtime_error("the session is short of the run: recording stopped: " +
                             recorder->failure());
}

void run(const RunOptions& options, bool recording) {
  const RigConfig config = configuration(options);
  if (config.simulated) {
    rt::VirtualClock virtual_clock(1'000'000'000);
    rt::Clock& clock =
        options.virtual_clock ? static_cast<rt::Clock&>(virtual_clock) : rt::monotonic_clock();
    SimulatedRig sim(clock, config);
    return run_loop(options, config, sim, recording);
  }
  if (options.virtual_clock)
    throw std::invalid_argument("--virtual-clock runs the simulated rig or a replay, not hardware");
  HardwareRig hardware(config);
  run_loop(options, config, hardware, recording);
}

// What `run` checks, then the files the configuration names, opened and read as `run` would.
void check_config(const std::string& file) {
  RunOptions options;
  options.config_file = file;
  const RigConfig config = configuration(options);
  const std::string& calibration = config.calibration.file;
  // Before the first `calibrate` the file is not there yet: `run` would refuse, but the
  // configuration itself is sound.
  if (!calibration.empty() && !std::filesystem::exists(calibration))
    std::cerr << "rgbt-rig: warning: calibration.file " << calibration
              << " does not exist yet: rgbt-rig calibrate --config " << file << " --out "
              << calibration << " writes it\n";
  else if (!calibration.empty())
    load_calibration(calibration);
  if (!config.sim.pairs_folder.empty() && !std::filesystem::is_directory(config.sim.pairs_folder))
    throw std::runtime_error(file + ": sim.pairs_folder: " + config.sim.pairs_folder +
                             " is not a folder");
  std::cout << file << ": valid (rig: " << (config.simulated ? "sim" : "hardware")
            << ", tracker: " << config.tracker << ")\n";
}

// The options `run` and `capture` share.
void add_loop_options(CLI::App* command, RunOptions& options) {
  command->add_option("--config", options.config_file,
                      "Rig configuration (YAML; config/sim.yaml, config/rig.yaml); none: the "
                      "simulated rig");
  command->add_option("--seconds", options.seconds, "How long to run (0: until stopped)")
      ->capture_default_str()
      ->check(within(run_seconds));
  command->add_option("--cycles", options.cycles, "Run this many cycles instead")
      ->check(within(run_cycles));
  command->add_option("--stats", options.stats, "Write the summary as JSON to this file")
      ->check(in_existing_folder());
  command->add_flag("--virtual-clock", options.virtual_clock,
                    "Run on a virtual clock: as fast as the machine allows, deterministic");
  command->add_option("--tracker", options.tracker, "Tracker to run (default: sgt)");
  command->add_option("--width", options.width, "Simulated cameras' width (default: 640)")
      ->check(within(frame_side_px));
  command->add_option("--height", options.height, "Simulated cameras' height (default: 480)")
      ->check(within(frame_side_px));
  command
      ->add_option("--rt-priority", options.rt.fifo_priority,
                   "SCHED_FIFO priority for the loop thread (0: none)")
      ->check(within(fifo_priority));
  command->add_flag("--lock-memory", options.rt.lock_memory, "mlockall the process");
  command->add_option("--cpu", options.rt.cpu, "Pin the loop thread to this CPU")
      ->check(within(cpu_number));
  command->add_flag("--check-calibration", options.check.measure,
                    "Measure the alignment with the collimator before starting, and compare");
  command->add_flag("--force", options.check.force,
                    "Track even when the alignment check fails (recorded in the session)");
  command->add_option("--console", options.console,
                      "Serve the operator's console at ADDR:PORT (docs/console.md); port 0: any "
                      "free one, printed");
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
  auto file = std::make_shared<std::string>();
  CLI::App* config = app.add_subcommand("config", "Check a rig configuration");
  config->add_option("--check", *file, "The YAML file to check")->required();
  config->callback([file] { check_config(*file); });
}

}  // namespace rgbt::app
