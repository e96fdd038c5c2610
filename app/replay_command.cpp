// `rgbt-rig replay`: hardware-in-the-loop replay of a capture session or a benchmark sequence
// through the same loop, with file-backed cameras and the simulated turntable behind the fake
// GPIO. On the virtual clock two runs write byte-identical outputs.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "app/rig_config.h"
#include "app/rig_console.h"
#include "base/atomic_file.h"
#include "eval/dataset.h"
#include "operator/console/console.h"
#include "rig/replay_rig.h"
#include "rig/rig_controls.h"
#include "rig/rig_pipeline.h"
#include "rig/session_folder.h"
#include "tracker/registry.h"

namespace rgbt::app {

using op::Console;
using op::ConsoleSettings;
using op::parse_listen;
using rig::complete_frames;
using rig::CycleRecord;
using rig::is_session;
using rig::LoopFigures;
using rig::LoopReport;
using rig::LoopRun;
using rig::RigLoop;
using rig::summary_text;
using rig::write_stats_json;

namespace {
namespace fs = std::filesystem;

struct ReplayOptions {
  std::string source;
  bool realtime = false;
  bool virtual_clock = false;
  std::string out;
  std::string stats;
  double fps = 30.0;        // for sequences without timestamps
  double hfov_deg = 0.0;    // the CCD's horizontal field of view, for the servo; 0: the config's
  std::string tracker;      // empty: the configuration's
  std::string config_file;  // empty: the session's own, or the defaults for a sequence
  std::string console;      // ADDR:PORT, with --realtime
};

// What a replay wrote, one line per tracked frame: the frame, the box, the table's angle.
struct ReplayOutput {
  std::string boxes;
  std::string angles;
};

// The configuration a replay runs on: --config's file, else what the session recorded (its last
// segment's), else (a benchmark sequence) the defaults; then what the command line says.
RigConfig replay_configuration(const ReplayOptions& options, bool session) {
  RigConfig config = default_rig_config();
  if (!options.config_file.empty()) {
    config = load_rig_config(options.config_file);
  } else if (session) {
    const rig::RecordedConfiguration recorded = rig::recorded_configuration(options.source);
    config = parse_rig_config(recorded.text, recorded.where);
    if (recorded.segments_differ)
      std::cerr << "note: " << options.source
                << "'s segments ran on different configurations: the replay takes the last "
                   "one's (--config FILE for another)\n";
  }
  if (!options.tracker.empty()) {
    check_tracker_name(options.tracker);
    config.tracker = options.tracker;
  }
  if (options.hfov_deg > 0) config.hfov_deg = config.sim.hfov_deg = options.hfov_deg;
  return config;
}

void replay(const ReplayOptions& options) {
  const fs::path folder = options.source;
  if (!fs::is_directory(folder / "visible") || !fs::is_directory(folder / "infrared"))
    throw std::runtime_error(folder.string() +
                             ": not a session or sequence (visible/ and infrared/)");
  // A session's complete frames only; a benchmark sequence's every frame.
  const bool session = is_session(folder);
  const std::size_t frames = session ? complete_frames(folder, "replay") : 0;
  if (session && frames == 0)
    throw std::runtime_error(folder.string() + ": the session holds no complete frame");
  const RigConfig config = replay_configuration(options, session);
  eval::Protocol protocol = eval::Protocol::rgbt234;
  const Box start = eval::initial_box(folder, eval::load_sequence_truth(folder, protocol, frames));
  rig::ReplaySource source;
  source.folder = folder;
  source.frames = frames;
  source.fps = options.fps;
  source.virtual_time = !options.realtime;
  // The lens the session was recorded through: the simulated CCD's, or the configured one's.
  rig::ReplayRig replayed(source, config.turntable,
                          config.simulated ? config.sim.hfov_deg : config.hfov_deg);
  rig::RigLoopConfig loop_config = config.loop;
  loop_config.period_ns = static_cast<std::int64_t>(1e9 / replayed.ccd().granted().fps);
  loop_config.camera_stall_ns = 10'000'000'000;  // a recording's pauses are not a stalled camera
  rig::RigPipeline pipeline(replayed, config, loop_config, nullptr);
  RigLoop& loop = pipeline.loop();
  loop.start_from(start);
  const drivers::CameraConfig ccd = replayed.ccd().granted();
  // The operator's console over the replay, as over the rig: a session's frames in the live
  // view, and a target dragged onto them taken at the next cycle.
  rig::TurntableControl table_control(replayed.table());
  std::unique_ptr<Console> console;
  std::function<void(const CycleRecord&)> observe_console;
  if (!options.console.empty()) {
    ConsoleSettings settings;
    parse_listen(options.console, settings);
    console = std::make_unique<Console>(settings, table_control, ccd.width, ccd.height);
    observe_console = attach_console(*console, loop);
    std::cout << "console: " << console->url() << " (token: " << console->token_where() << ")"
              << std::endl;
  }
  ReplayOutput out;
  LoopRun drive;
  drive.virtual_clock = source.virtual_time;
  drive.on_record = [&out, &observe_console](const CycleRecord& r) {
    if (observe_console) observe_console(r);
    if (!r.tracked) return;
    char line[160];
    std::snprintf(line, sizeof line, "%llu,%.2f,%.2f,%.2f,%.2f\n",
                  static_cast<unsigned long long>(r.visible_sequence + 1), r.box.x, r.box.y,
                  r.box.w, r.box.h);
    out.boxes += line;
    std::snprintf(line, sizeof line, "%llu,%.4f\n",
                  static_cast<unsigned long long>(r.visible_sequence + 1), r.table_at_exposure_deg);
    out.angles += line;
  };
  const std::int64_t started = rt::monotonic_ns();
  const LoopReport report = pipeline.drive(drive);
  const double wall_s = static_cast<double>(rt::monotonic_ns() - started) / 1e9;
  const LoopFigures figures = report.figures(loop);
  std::cout << "replayed " << folder.string() << " (" << replayed.ccd().frames() << " frames, "
            << (source.virtual_time ? "virtual clock" : "real time") << "), " << config.tracker
            << "\n"
            << summary_text(figures);
  if (source.virtual_time)
    std::printf("replay rate %.1f frames/s of wall time\n",
                static_cast<double>(figures.tracked) / wall_s);
  if (!options.out.empty()) {
    fs::create_directories(options.out);
    base::write_file_atomically(fs::path(options.out) / "boxes.txt", out.boxes);
    base::write_file_atomically(fs::path(options.out) / "turntable.txt", out.angles);
    if (const std::size_t lost =
            replayed.write_gpio_trace(fs::path(options.out) / "gpio-trace.txt");
        lost > 0)
      std::cout << "note: gpio-trace.txt stops short: " << lost << " later edges were not kept\n";
  }
  if (!options.stats.empty()) write_stats_json(options.stats, figures);
}

}  // namespace

void add_replay_command(CLI::App& app) {
  auto options = std::make_shared<ReplayOptions>();
  CLI::App* command = app.add_subcommand(
      "replay",
      "Replay a capture session or an RGBT234 sequence through the rig loop (file-backed "
      "cameras, simulated turntable)");
  command->add_option("SESSION_OR_SEQUENCE", options->source, "Folder with visible/ and infrared/")
      ->required();
  auto* realtime = command->add_flag("--realtime", options->realtime,
                                     "Pace frames by their timestamps on the real clock");
  command
      ->add_flag("--virtual-clock", options->virtual_clock,
                 "As fast as possible, deterministic (the default)")
      ->excludes(realtime);
  command->add_option("--out", options->out,
                      "Write boxes.txt, turntable.txt and gpio-trace.txt here");
  command->add_option("--stats", options->stats, "Write the summary as JSON to this file")
      ->check(in_existing_folder());
  command->add_option("--fps", options->fps, "Frame rate of a sequence without timestamps")
      ->capture_default_str()
      ->check(within(camera_fps));
  command->add_option("--config", options->config_file,
                      "Replay on this rig configuration instead of the one the session recorded "
                      "(a sequence: instead of the defaults)");
  command
      ->add_option("--hfov", options->hfov_deg,
                   "The CCD's horizontal field of view, degrees (default: the configuration's)")
      ->check(within(field_of_view_deg));
  command->add_option("--tracker", options->tracker,
                      "Tracker to run (default: the configuration's, sgt unless it says)");
  // On the virtual clock the replay runs faster than anyone could watch or steer it.
  command
      ->add_option("--console", options->console,
                   "With --realtime: serve the operator's console at ADDR:PORT (docs/console.md)")
      ->needs(realtime);
  command->callback([options] { replay(*options); });
}

}  // namespace rgbt::app
