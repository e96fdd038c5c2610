// Proves the per-frame paths allocate nothing: every operator new and malloc of the process is
// counted while SGT's update() runs on real sequences (Eigen's own guard armed too) and while a
// camera streams and converts frames; with the console attached and a viewer watching, those of
// the loop's thread (the console's own threads allocate as they please).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <opencv2/imgcodecs.hpp>
#include <thread>

#include "app/rig_config.h"
#include "drivers/camera/fake_v4l2_io.h"
#include "drivers/camera/file_camera.h"
#include "drivers/camera/frame_conversion.h"
#include "drivers/camera/v4l2_camera.h"
#include "eval/dataset.h"
#include "eval/sequence_images.h"
#include "operator/console/console.h"
#include "rig/rig_controls.h"
#include "rig/rig_loop.h"
#include "rig/simulated_rig.h"
#include "rt/monotonic_clock.h"
#include "tests/unit/test_data.h"
#include "tracker/sgt/sgt_tracker.h"

// Last: it brings <resolv.h>, whose `_res` macro would rewrite Eigen's parameters of that name.
#include <httplib.h>

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* pointer, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* pointer);
}

namespace {

std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
std::atomic<std::thread::id> counted_thread{};  // none: every thread's allocations count

void note_allocation() {
  if (!counting.load(std::memory_order_relaxed)) return;
  const std::thread::id only = counted_thread.load(std::memory_order_relaxed);
  if (only == std::thread::id{} || only == std::this_thread::get_id())
    allocations.fetch_add(1, std::memory_order_relaxed);
}

}  // namespace

// glibc lets a program interpose the C allocator; the originals stay reachable as __libc_*.
extern "C" {
void* malloc(std::size_t size) {
  note_allocation();
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  note_allocation();
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, std::size_t size) {
  note_allocation();
  return __libc_realloc(pointer, size);
}
void free(void* pointer) { __libc_free(pointer); }
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  note_allocation();
  *out = __libc_memalign(alignment, size);
  return *out ? 0 : ENOMEM;
}
}

void* operator new(std::size_t size) {
  note_allocation();
  if (void* p = __libc_malloc(size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, std::align_val_t alignment) {
  note_allocation();
  if (void* p = __libc_memalign(static_cast<std::size_t>(alignment), size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size, std::align_val_t alignment) {
  return operator new(size, alignment);
}
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }

namespace rgbt::sgt {
namespace {

std::vector<FrameSet> decode(const std::filesystem::path& folder) {
  const eval::SequenceFiles files = eval::find_sequence_files(folder);
  std::vector<FrameSet> frames;
  for (std::size_t i = 0; i < files.frames(); ++i) frames.push_back(eval::decode_frame(files, i));
  return frames;
}

// Frames 1, 2, …, last, last − 1, … back and forth, so short sequences give 100+ updates.
long allocations_over_updates(const std::filesystem::path& folder, int updates) {
  const std::vector<FrameSet> frames = decode(folder);
  eval::Protocol protocol = eval::Protocol::rgbt234;
  const Box start = eval::initial_box(folder, eval::load_sequence_truth(folder, protocol));
  SgtTracker tracker;
  tracker.init(frames[0], start);
  const int period = 2 * (static_cast<int>(frames.size()) - 1);
  allocations = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  counting = true;
  for (int k = 1; k <= updates; ++k) {
    const int phase = k % period;
    tracker.update(frames[static_cast<std::size_t>(
        phase < static_cast<int>(frames.size()) ? phase : period - phase)]);
  }
  counting = false;
  Eigen::internal::set_is_malloc_allowed(true);
  return allocations.load();
}

TEST(SgtAllocations, CountingWorks) {
  allocations = 0;
  counting = true;
  auto* p = new int(3);
  void* q = std::malloc(16);
  counting = false;
  delete p;
  std::free(q);
  EXPECT_EQ(allocations.load(), 2);
}

TEST(SgtAllocations, NoneInUpdateOnVot15Car1) {
  RGBT_REQUIRE_SHARED_DATA(car, "sequences/vot15_car1");
  EXPECT_EQ(allocations_over_updates(car, 150), 0);
}

// The target gone behind a flat grey frame: SGT turns lost and searches the frame's tiles for it,
// still without an allocation.
TEST(SgtAllocations, NoneWhileLostAndSearchingTheFrame) {
  RGBT_REQUIRE_SHARED_DATA(car, "sequences/vot15_car1");
  const std::vector<FrameSet> frames = decode(car);
  eval::Protocol protocol = eval::Protocol::rgbt234;
  const Box start = eval::initial_box(car, eval::load_sequence_truth(car, protocol));
  SgtTracker tracker;
  tracker.init(frames[0], start);
  for (std::size_t k = 1; k <= 20; ++k) tracker.update(frames[k]);
  const FrameSet blank{cv::Mat(frames[0].visible.size(), CV_8UC3, cv::Scalar(128, 128, 128)), {}};
  allocations = 0;
  Eigen::internal::set_is_malloc_allowed(false);
  counting = true;
  TrackResult last;
  for (int k = 0; k < 40; ++k) last = tracker.update(blank);
  counting = false;
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(last.state, TrackState::lost);
  EXPECT_EQ(allocations.load(), 0);
}

TEST(SgtAllocations, NoneInUpdateOnTnoRgbt) {
  RGBT_REQUIRE_SHARED_DATA(tno, "tno");
  EXPECT_EQ(allocations_over_updates(tno / "tno_duine", 120), 0);
  EXPECT_EQ(allocations_over_updates(tno / "tno_tree", 120), 0);
}

}  // namespace
}  // namespace rgbt::sgt

namespace rgbt::drivers {
namespace {

std::int64_t soon() { return rt::monotonic_ns() + 100'000'000; }

// Grabs, converts and releases 100 frames after start(), counting allocations.
long allocations_while_streaming(PixelFormat format) {
  convert_on_calling_thread();
  FakeV4l2Io io("/dev/video-fake");
  V4l2Camera camera(io);
  CameraConfig config;
  config.device = "/dev/video-fake";
  config.format = format;
  camera.configure(config);
  cv::Mat bgr(camera.granted().height, camera.granted().width, CV_8UC3);
  cv::Mat grey(camera.granted().height, camera.granted().width, CV_8UC1);
  ThermalConverter thermal;
  camera.start();
  CameraFrame frame;
  allocations = 0;
  counting = true;
  for (int k = 0; k < 100; ++k) {
    if (camera.next(soon(), frame) != NextStatus::frame) continue;
    if (format == PixelFormat::y16) {
      thermal.convert(frame, grey);
    } else {
      to_bgr(frame, bgr);
    }
    camera.release(frame);
  }
  counting = false;
  EXPECT_EQ(camera.counters().delivered, 100u);
  return allocations.load();
}

TEST(CameraAllocations, NoneWhileGrabbingAndConverting) {
  for (const PixelFormat format : {PixelFormat::yuyv, PixelFormat::uyvy, PixelFormat::rgb24,
                                   PixelFormat::grey, PixelFormat::y16}) {
    EXPECT_EQ(allocations_while_streaming(format), 0) << to_string(format);
  }
}

// MJPEG is the one format whose conversion allocates (inside cv::imdecode): measure how much, so
// the rig's budget can count it, and keep it bounded.
TEST(CameraAllocations, MjpegDecodingAllocationsAreMeasured) {
  convert_on_calling_thread();
  cv::Mat scene(480, 640, CV_8UC3);
  cv::randu(scene, cv::Scalar::all(0), cv::Scalar::all(255));
  std::vector<std::uint8_t> jpeg;
  cv::imencode(".jpg", scene, jpeg);
  CameraFrame frame;
  frame.data = jpeg.data();
  frame.bytes = static_cast<std::uint32_t>(jpeg.size());
  frame.width = 640;
  frame.height = 480;
  frame.format = PixelFormat::mjpeg;
  cv::Mat bgr(480, 640, CV_8UC3);
  to_bgr(frame, bgr);
  allocations = 0;
  counting = true;
  for (int k = 0; k < 50; ++k) to_bgr(frame, bgr);
  counting = false;
  const double per_frame = static_cast<double>(allocations.load()) / 50.0;
  RecordProperty("allocations_per_mjpeg_frame", std::to_string(per_frame));
  std::printf("MJPEG 640x480: %.1f allocations per decoded frame\n", per_frame);
  EXPECT_GT(per_frame, 0.0);   // if OpenCV stops allocating, docs/commands.md's caveat can go
  EXPECT_LE(per_frame, 32.0);  // 16 measured with OpenCV 4.6
}

// Replays a Y16 container with every fault on, converting each frame, counting allocations.
TEST(CameraAllocations, NoneWhileReplayingAContainerWithFaults) {
  convert_on_calling_thread();
  const std::filesystem::path file = test::scratch_folder() / "thermal.rgbtraw";
  const FrameLayout layout{640, 480, PixelFormat::y16, 1280};
  {
    RawContainerWriter writer(file, layout, true, 30.0);
    const std::vector<std::uint8_t> pixels(layout.frame_bytes(), 0x40);
    for (int k = 0; k < 8; ++k) writer.append(pixels.data(), k * 33'333'333LL);
    writer.finish();
  }
  rt::VirtualClock clock;
  FileCameraOptions options;
  options.loop = true;
  options.faults = parse_faults(
      "drop_probability=0.1,stall_every=7,stall_ms=20,corrupt_every=3,jitter_us=200,"
      "flat_field_every_s=1,flat_field_ms=300");
  FileCamera camera(options, clock);
  CameraConfig config;
  config.device = file.string();
  camera.configure(config);
  cv::Mat grey(480, 640, CV_8UC1);
  ThermalConverter thermal;
  camera.start();
  CameraFrame frame;
  allocations = 0;
  counting = true;
  for (int k = 0; k < 200; ++k) {
    if (camera.next(clock.now_ns() + 1'000'000'000, frame) == NextStatus::frame)
      thermal.convert(frame, grey);
  }
  counting = false;
  EXPECT_EQ(allocations.load(), 0);
  EXPECT_GT(camera.counters().delivered, 150u);
}

}  // namespace
}  // namespace rgbt::drivers

namespace rgbt::app {

// The tests reach the rooms the application assembles.
using namespace rig;
using namespace op;
namespace {

// The whole rig loop on the simulated rig, on a virtual clock so the cameras render and the
// turntable steps on this thread too: `cycles` cycles of pairing, registering the misaligned
// thermal camera, SGT, servo, stepping and watching the alignment; with `console`, also taking
// its commands and copying every cycle's frames into the live view while a viewer watches.
// `slow_thermal`: a Lepton's 8.7 Hz thermal camera, whose frames the loop reuses, moved for the
// table's turn, and, past an age limit of 80 ms (a third of the cycles), leaves out.
void expect_no_allocations_over(int cycles, bool console, bool slow_thermal = false) {
  // Longer than an estimate's stages at 320x240: 15 at least, 34 if every refinement took all
  // its steps.
  constexpr int drift_every = 40;
  rt::VirtualClock clock(1'000'000'000);
  RigConfig config = default_rig_config();
  if (slow_thermal) config.sim.thermal_fps = 8.7;
  config.sim.width = 320;
  config.sim.height = 240;
  config.sim.misalign_x_px = 1.5;
  SimulatedRig sim(clock, config);
  sim.home();
  CaptureThread visible(sim.ccd(), CaptureBand::visible);
  CaptureThread thermal(sim.thermal(), CaptureBand::thermal);
  calibration::AlignmentModel registration;
  registration.matrix(0, 2) = -1.5;
  thermal.register_onto_ccd(registration, {320, 240});
  calibration::DriftMonitorConfig drift;
  drift.estimator.width = 320;
  drift.estimator.height = 240;
  drift.estimator.search_px = 8;
  drift.every = drift_every;
  calibration::DriftMonitor monitor(drift);
  sgt::SgtTracker tracker;
  drivers::ServoConfig servo_config;
  servo_config.focal_px = sim.ccd().focal_px();
  drivers::AxisServo servo(servo_config);
  drivers::convert_on_calling_thread();
  sim.ccd().start();
  sim.thermal().start();
  RigLoopConfig loop_config;
  if (slow_thermal) loop_config.thermal_max_age_ns = 80'000'000;
  RigLoop loop(sim.simulator(), visible, thermal, tracker, sim.table(), servo, loop_config);
  loop.pump_cameras_in_loop(true);
  loop.watch_alignment(&monitor);
  ConsoleSettings settings;
  settings.port = ConsoleSettings::any_free_port;
  settings.token = "allocation-test-token";
  settings.view_fps = 30;  // a view copy every cycle
  TurntableControl table(sim.table());
  std::optional<Console> attached;
  std::atomic<int> views_seen{0};
  std::atomic<bool> done{false};
  std::thread viewer;
  if (console) {
    attached.emplace(settings, table, 320, 240);
    loop.topic().subscribe(attached->view());
    loop.take_commands(&attached->commands());
    viewer = std::thread([&] {
      httplib::Client client("127.0.0.1", attached->port());
      client.Get("/stream/visible?token=" + settings.token, [&](const char*, std::size_t) {
        views_seen.fetch_add(1);
        return !done.load();
      });
    });
    while (views_seen.load() == 0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    counted_thread = std::this_thread::get_id();
  }
  CycleRecord record;
  for (int k = 0; k < 30; ++k) {  // start-up: the tracker's first frame, the first records
    loop.cycle();
    while (loop.records().pop(record)) {
    }
  }
  const int views_before = views_seen.load();
  allocations = 0;
  counting = true;
  Eigen::internal::set_is_malloc_allowed(false);
  int tracked = 0;
  int reused = 0;
  int too_old = 0;
  for (int k = 0; k < cycles; ++k) {
    ASSERT_TRUE(loop.cycle());
    while (loop.records().pop(record)) {
      tracked += record.tracked ? 1 : 0;
      reused += record.thermal == ThermalUse::reused ? 1 : 0;
      too_old += record.thermal == ThermalUse::too_old ? 1 : 0;
    }
    // Real time for the console's encoder to take views while the virtual clock runs flat out.
    if (console) std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  Eigen::internal::set_is_malloc_allowed(true);
  counting = false;
  counted_thread = std::thread::id{};
  EXPECT_EQ(allocations.load(), 0);
  EXPECT_EQ(tracked, cycles);
  if (slow_thermal) {  // both of the new paths were taken
    EXPECT_GT(reused, cycles / 3);
    EXPECT_GT(too_old, cycles / 6);
  }
  // An estimate starts only on a cycle with a thermal frame and the table still between the two
  // exposures: with the slow camera, on fewer cycles than every 40th (5 of 300 here).
  const int every = slow_thermal ? 2 * drift_every : drift_every;
  EXPECT_GE(monitor.state().estimates, static_cast<std::uint64_t>(cycles / every));
  EXPECT_TRUE(monitor.state().known);
  if (console) {
    EXPECT_GT(views_seen.load() - views_before, 10);  // the viewer saw the loop's frames
    done = true;
    viewer.join();
  }
}

TEST(RigLoopAllocations, NoneOverAThousandCycles) { expect_no_allocations_over(1000, false); }

TEST(RigLoopAllocations, NoneWhileReusingASlowThermalCamerasFrames) {
  expect_no_allocations_over(300, false, true);
}

// 300 cycles: the loop's path with the console differs from the above by the view's copy and the
// command ring alone, each taken every cycle here.
TEST(RigLoopAllocations, NoneOnTheLoopsThreadWithAConsoleViewerWatching) {
  expect_no_allocations_over(300, true);
}

}  // namespace
}  // namespace rgbt::app
