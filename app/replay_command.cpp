// `rgbt-rig replay`: hardware-in-the-loop replay of a capture session or a benchmark sequence
// through the same loop, with file-backed cameras and the simulated turntable behind the fake
// GPIO. On the virtual clock two runs write byte-identical outputs.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "app/console/console.h"
#include "app/loop_runner.h"
#include "app/session_folder.h"
#include "base/atomic_file.h"
#include "drivers/camera/file_camera.h"
#include "drivers/sim/sim_rig.h"
#include "eval/dataset.h"
#include "tracker/registry.h"

namespace rgbt::app {
namespace {
namespace fs = std::filesystem;

struct ReplayOptions {
  std::string source;
  bool realtime = false;
  bool virtual_clock = false;
  std::string out;
  std::string stats;
  double fps = 30.0;       // for sequences without timestamps
  double hfov_deg = 40.0;  // the CCD's horizontal field of view, for the servo's focal length
  std::string tracker = "sgt";
  std::string console;  // ADDR:PORT, with --realtime
};

// What a replay wrote, one line per tracked frame: the frame, the box, the table's angle.
struct ReplayOutput {
  std::string boxes;
  std::string angles;
};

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
  eval::Protocol protocol = eval::Protocol::rgbt234;
  const Box start = eval::initial_box(folder, eval::load_sequence_truth(folder, protocol, frames));
  const bool virtual_time = !options.realtime;
  rt::VirtualClock virtual_clock(1'000'000'000);
  rt::Clock& base = virtual_time ? static_cast<rt::Clock&>(virtual_clock) : rt::monotonic_clock();
  drivers::sim::SceneConfig no_scene;
  no_scene.height = 16;
  no_scene.pixels_per_degree = 1.0;
  const drivers::TurntableMechanics mechanics;
  drivers::sim::PlantConfig plant;
  plant.steps_per_degree = mechanics.steps_per_degree();
  drivers::sim::SimRig rig(base, no_scene, plant);
  drivers::Turntable table(mechanics, rig.gpio());
  rig.attach(&table);
  if (!virtual_time) table.start_thread(base);
  drivers::home_and_wait(table, rig, 30'000'000'000);
  drivers::FileCameraOptions paced;
  paced.fps = options.fps;
  paced.first_frames = frames;
  drivers::FileCamera ccd(paced, rig);
  drivers::FileCamera ir(paced, rig);
  drivers::CameraConfig source;
  source.device = (folder / "visible").string();
  ccd.configure(source);
  source.device = (folder / "infrared").string();
  ir.configure(source);
  CaptureThread visible(ccd, CaptureBand::visible);
  CaptureThread thermal(ir, CaptureBand::thermal);
  const std::unique_ptr<Tracker> tracker = make_tracker(options.tracker);
  drivers::ServoConfig servo_config;
  servo_config.focal_px = drivers::focal_length_px(ccd.granted().width, options.hfov_deg);
  drivers::AxisServo servo(servo_config);
  drivers::convert_on_calling_thread();
  RigLoopConfig config;
  config.period_ns = static_cast<std::int64_t>(1e9 / ccd.granted().fps);
  config.camera_stall_ns = 10'000'000'000;  // a recording's pauses are not a stalled camera
  ccd.start();
  ir.start();
  RigLoop loop(rig, visible, thermal, *tracker, table, servo, config);
  loop.start_from(start);
  // The operator's console over the replay, as over the rig: a session's frames in the live
  // view, and a target dragged onto them taken at the next cycle.
  std::unique_ptr<Console> console;
  std::function<void(const CycleRecord&)> observe_console;
  if (!options.console.empty()) {
    ConsoleSettings settings;
    parse_console_listen(options.console, settings);
    console = std::make_unique<Console>(settings, table, ccd.granted().width, ccd.granted().height);
    observe_console = attach_console(*console, loop);
    std::cout << "console: " << console->url() << " (token: " << console->token_where() << ")"
              << std::endl;
  }
  ReplayOutput out;
  LoopRun drive;
  drive.virtual_clock = virtual_time;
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
  const LoopReport report = drive_loop(loop, visible, thermal, table, rig, drive);
  const double wall_s = static_cast<double>(rt::monotonic_ns() - started) / 1e9;
  table.stop_thread();
  const LoopFigures figures = report.figures(loop);
  std::cout << "replayed " << folder.string() << " (" << ccd.frames() << " frames, "
            << (virtual_time ? "virtual clock" : "real time") << "), " << options.tracker << "\n"
            << summary_text(figures);
  if (virtual_time)
    std::printf("replay rate %.1f frames/s of wall time\n",
                static_cast<double>(figures.tracked) / wall_s);
  if (!options.out.empty()) {
    fs::create_directories(options.out);
    base::write_file_atomically(fs::path(options.out) / "boxes.txt", out.boxes);
    base::write_file_atomically(fs::path(options.out) / "turntable.txt", out.angles);
    drivers::write_gpio_edges(fs::path(options.out) / "gpio-trace.txt", rig.gpio().edges());
    if (rig.gpio().edges_not_kept() > 0)
      std::cout << "note: gpio-trace.txt stops short: " << rig.gpio().edges_not_kept()
                << " later edges were not kept\n";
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
  command->add_option("--hfov", options->hfov_deg, "The CCD's horizontal field of view, degrees")
      ->capture_default_str()
      ->check(within(field_of_view_deg));
  command->add_option("--tracker", options->tracker, "Tracker to run")->capture_default_str();
  // On the virtual clock the replay runs faster than anyone could watch or steer it.
  command
      ->add_option("--console", options->console,
                   "With --realtime: serve the operator's console at ADDR:PORT (docs/console.md)")
      ->needs(realtime);
  command->callback([options] { replay(*options); });
}

}  // namespace rgbt::app
