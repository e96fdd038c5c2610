// The file-backed camera: serving folders and containers, pacing by rate or timestamps on a
// virtual clock, looping, each seeded fault, 16-bit thermal, bad files, and two in step.
#include "drivers/camera/file_camera.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>

#include "eval/synthetic_sequence.h"
#include "tests/unit/test_data.h"

namespace rgbt::drivers {
namespace {

constexpr std::int64_t ms = 1'000'000;
constexpr std::int64_t far_off = std::numeric_limits<std::int64_t>::max();

std::filesystem::path sequence(int frames = 12) {
  const std::filesystem::path folder = test::scratch_folder() / "seq";
  eval::SyntheticSequenceSpec spec;
  spec.frames = frames;
  eval::write_synthetic_sequence(folder, spec);
  return folder;
}

CameraConfig source(const std::filesystem::path& path) {
  CameraConfig c;
  c.device = path.string();
  return c;
}

FileCameraOptions at_fps(double fps, FileCameraFaults faults = {}, bool loop = false) {
  FileCameraOptions options;
  options.pacing = Pacing::nominal;
  options.fps = fps;
  options.loop = loop;
  options.faults = faults;
  return options;
}

// Every frame the camera gives until it ends or `limit` frames, on a clock that never waits.
std::vector<CameraFrame> drain(FileCamera& camera, std::size_t limit = 10'000) {
  std::vector<CameraFrame> frames;
  CameraFrame frame;
  while (frames.size() < limit && camera.next(far_off, frame) == NextStatus::frame)
    frames.push_back(frame);
  return frames;
}

TEST(FileCamera, ServesTheDecodedImagesInOrder) {
  const std::filesystem::path seq = sequence();
  FileCameraOptions options;
  options.pacing = Pacing::unpaced;
  FileCamera camera(options);
  camera.configure(source(seq / "visible"));
  EXPECT_EQ(camera.granted().format, PixelFormat::bgr24);
  EXPECT_EQ(camera.granted().width, 320);
  camera.start();
  const std::vector<CameraFrame> frames = drain(camera);
  ASSERT_EQ(frames.size(), 12u);
  for (std::uint64_t k = 0; k < 12; ++k) EXPECT_EQ(frames[k].sequence, k);
  const cv::Mat expected = cv::imread((seq / "visible" / "00006v.png").string());
  EXPECT_EQ(std::memcmp(frames[5].data, expected.data, frames[5].bytes), 0);
  CameraFrame after;
  EXPECT_EQ(camera.next(far_off, after), NextStatus::lost);
}

TEST(FileCamera, PacesAtTheNominalRateOnTheVirtualClock) {
  rt::VirtualClock clock(5 * ms);
  FileCamera camera(at_fps(100.0), clock);
  camera.configure(source(sequence() / "infrared"));
  EXPECT_EQ(camera.granted().format, PixelFormat::grey);
  camera.start();
  CameraFrame frame;
  ASSERT_EQ(camera.next(far_off, frame), NextStatus::frame);
  EXPECT_EQ(frame.timestamp_ns, 5 * ms);
  ASSERT_EQ(camera.next(far_off, frame), NextStatus::frame);
  EXPECT_EQ(frame.timestamp_ns, 15 * ms);
  EXPECT_EQ(clock.now_ns(), 15 * ms);
  // A deadline before the next frame is due: a timeout at the deadline, and the frame after it.
  EXPECT_EQ(camera.next(clock.now_ns() + 4 * ms, frame), NextStatus::timeout);
  EXPECT_EQ(clock.now_ns(), 19 * ms);
  ASSERT_EQ(camera.next(far_off, frame), NextStatus::frame);
  EXPECT_EQ(frame.timestamp_ns, 25 * ms);
  EXPECT_EQ(camera.counters().timed_out, 1u);
}

TEST(FileCamera, WaitsOnTheRealClockToo) {
  FileCamera camera(at_fps(100.0));
  camera.configure(source(sequence() / "infrared"));
  camera.start();
  CameraFrame frame;
  const std::int64_t started = rt::monotonic_ns();
  for (int k = 0; k < 3; ++k)
    ASSERT_EQ(camera.next(rt::monotonic_ns() + 1000 * ms, frame), NextStatus::frame);
  EXPECT_GE(rt::monotonic_ns() - started, 20 * ms);  // frames 0, 1, 2 at 0, 10, 20 ms
}

TEST(FileCamera, PacesByRecordedTimestampsAndLoopsOnThem) {
  const std::filesystem::path infrared = sequence(4) / "infrared";
  std::ofstream(infrared / timestamps_file_name)
      << "1000000000\n1040000000\n1050000000\n1110000000\n";
  rt::VirtualClock clock;
  FileCameraOptions options;
  options.loop = true;
  FileCamera camera(options, clock);
  camera.configure(source(infrared));
  camera.start();
  std::vector<std::int64_t> stamps;
  for (const CameraFrame& f : drain(camera, 6)) stamps.push_back(f.timestamp_ns / ms);
  // The lap is the recording's span plus one mean interval (110 + 110/3 ms).
  EXPECT_EQ(stamps, (std::vector<std::int64_t>{0, 40, 50, 110, 146, 186}));
}

// Frames stamped at one instant (a container may hold them) still loop forward in time: a lap
// closes with the nominal period, so with every frame dropped the deadline comes, as it must.
TEST(FileCamera, LoopsForwardOnFramesStampedAtOneInstant) {
  const std::filesystem::path infrared = sequence(3) / "infrared";
  std::ofstream(infrared / timestamps_file_name) << "1000000000\n1000000000\n1000000000\n";
  FileCameraOptions options;
  options.loop = true;
  options.fps = 10.0;
  rt::VirtualClock clock;
  FileCamera camera(options, clock);
  camera.configure(source(infrared));
  camera.start();
  std::vector<std::int64_t> stamps;
  for (const CameraFrame& f : drain(camera, 6)) stamps.push_back(f.timestamp_ns / ms);
  EXPECT_EQ(stamps, (std::vector<std::int64_t>{0, 0, 0, 100, 100, 100}));

  options.faults.drop_every = 1;
  FileCamera dropping(options, clock);
  dropping.configure(source(infrared));
  dropping.start();
  CameraFrame frame;
  EXPECT_EQ(dropping.next(clock.now_ns() + 10 * ms, frame), NextStatus::timeout);
}

TEST(FileCamera, DropsEveryNthAndLoops) {
  FileCameraFaults faults;
  faults.drop_every = 3;
  rt::VirtualClock clock;
  FileCamera camera(at_fps(1000.0, faults, true), clock);
  camera.configure(source(sequence() / "infrared"));
  camera.start();
  const std::vector<CameraFrame> frames = drain(camera, 20);
  EXPECT_EQ(frames[2].sequence, 3u);  // the 3rd frame (sequence 2) dropped
  EXPECT_EQ(frames[1].flags & frame_flags::after_gap, 0u);
  EXPECT_NE(frames[2].flags & frame_flags::after_gap, 0u);
  EXPECT_EQ(frames.back().sequence, 28u);  // 20 kept out of 0..28, 9 dropped between
  EXPECT_EQ(frames.back().slot, 28 % 12);  // looped over the 12 images
  EXPECT_EQ(camera.counters().dropped, 9u);
}

std::vector<std::uint64_t> sequences_kept(std::uint64_t seed, std::size_t frames) {
  FileCameraFaults faults;
  faults.seed = seed;
  faults.drop_probability = 0.3;
  rt::VirtualClock clock;
  FileCamera camera(at_fps(1000.0, faults, true), clock);
  camera.configure(source(sequence() / "infrared"));
  camera.start();
  std::vector<std::uint64_t> kept;
  for (const CameraFrame& f : drain(camera, frames)) kept.push_back(f.sequence);
  return kept;
}

TEST(FileCamera, RandomDropsRepeatWithTheirSeed) {
  const std::vector<std::uint64_t> first = sequences_kept(7, 1000);
  EXPECT_EQ(sequences_kept(7, 1000), first);
  EXPECT_NE(sequences_kept(8, 1000), first);
  const double dropped = 1.0 - 1000.0 / static_cast<double>(first.back() + 1);
  EXPECT_NEAR(dropped, 0.3, 0.04);
}

TEST(FileCamera, AStallDelaysDeliveryButNotTimestamps) {
  FileCameraFaults faults;
  faults.stall_every = 5;
  faults.stall_ms = 50;
  rt::VirtualClock clock;
  FileCamera camera(at_fps(100.0, faults), clock);
  camera.configure(source(sequence() / "infrared"));
  camera.start();
  CameraFrame frame;
  std::vector<std::int64_t> delivered;
  std::vector<std::int64_t> exposed;
  while (camera.next(far_off, frame) == NextStatus::frame) {
    delivered.push_back(clock.now_ns() / ms);
    exposed.push_back(frame.timestamp_ns / ms);
  }
  EXPECT_EQ(exposed, (std::vector<std::int64_t>{0, 10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110}));
  // The 5th frame (40 ms) comes 50 ms late; those due meanwhile follow at once; the 10th stalls.
  EXPECT_EQ(delivered,
            (std::vector<std::int64_t>{0, 10, 20, 30, 90, 90, 90, 90, 90, 140, 140, 140}));
}

TEST(FileCamera, CorruptsEveryNthFrameInOneBand) {
  const std::filesystem::path visible = sequence() / "visible";
  FileCameraFaults faults;
  faults.corrupt_every = 2;
  rt::VirtualClock clock;
  FileCamera camera(at_fps(30.0, faults), clock);
  camera.configure(source(visible));
  camera.start();
  const std::vector<CameraFrame> frames = drain(camera, 2);
  const cv::Mat first = cv::imread((visible / "00001v.png").string());
  const cv::Mat second = cv::imread((visible / "00002v.png").string());
  EXPECT_EQ(std::memcmp(frames[0].data, first.data, frames[0].bytes), 0);
  EXPECT_EQ(frames[0].flags, 0u);
  EXPECT_EQ(frames[1].flags, frame_flags::injected_fault);
  int damaged_rows = 0;
  for (int row = 0; row < second.rows; ++row) {
    if (std::memcmp(frames[1].data + row * frames[1].stride, second.ptr(row), frames[1].stride) !=
        0)
      ++damaged_rows;
  }
  EXPECT_EQ(damaged_rows, second.rows / 8);
}

TEST(FileCamera, JittersTimestampsWithinTheBound) {
  FileCameraFaults faults;
  faults.jitter_us = 500;
  rt::VirtualClock clock;
  FileCamera camera(at_fps(100.0, faults, true), clock);
  camera.configure(source(sequence() / "infrared"));
  camera.start();
  double largest = 0.0;
  double square_sum = 0.0;
  const std::vector<CameraFrame> frames = drain(camera, 400);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const double error_us =
        static_cast<double>(frames[k].timestamp_ns - static_cast<std::int64_t>(k) * 10 * ms) / 1e3;
    largest = std::max(largest, std::abs(error_us));
    square_sum += error_us * error_us;
  }
  EXPECT_LE(largest, 500.0);
  // Uniform over ±500 µs has an RMS of 289 µs.
  EXPECT_NEAR(std::sqrt(square_sum / 400.0), 289.0, 30.0);
}

TEST(FileCamera, PausesLikeAThermalCameraFlatFieldCorrection) {
  FileCameraFaults faults;
  faults.flat_field_every_s = 1.0;
  faults.flat_field_ms = 500.0;
  rt::VirtualClock clock;
  FileCamera camera(at_fps(30.0, faults, true), clock);
  camera.configure(source(sequence() / "infrared"));
  camera.start();
  std::vector<std::int64_t> gaps;
  const std::vector<CameraFrame> frames = drain(camera, 60);
  for (std::size_t k = 1; k < frames.size(); ++k) {
    const std::int64_t interval = frames[k].timestamp_ns - frames[k - 1].timestamp_ns;
    if (interval > 100 * ms) gaps.push_back(frames[k - 1].timestamp_ns / ms);
  }
  // Frames stop at 1 s and 2 s for half a second; 15 of 30 each time are never delivered.
  EXPECT_EQ(gaps, (std::vector<std::int64_t>{966, 1966}));
  EXPECT_EQ(camera.counters().dropped, 30u);
}

TEST(FileCamera, Serves16BitThermalAsY16) {
  const std::filesystem::path dir = test::scratch_folder() / "raw";
  std::filesystem::create_directories(dir);
  for (int k = 0; k < 3; ++k) {
    cv::imwrite((dir / ("0000" + std::to_string(k) + "i.png")).string(),
                cv::Mat(24, 32, CV_16UC1, cv::Scalar(1000 + 500 * k)));
  }
  FileCamera camera;
  camera.configure(source(dir));
  EXPECT_EQ(camera.granted().format, PixelFormat::y16);
  camera.start();
  CameraFrame frame;
  ASSERT_EQ(camera.next(far_off, frame), NextStatus::frame);
  std::uint16_t value = 0;
  std::memcpy(&value, frame.data, 2);
  EXPECT_EQ(value, 1000);
}

std::string configure_error(const std::filesystem::path& path) {
  try {
    FileCamera camera;
    camera.configure(source(path));
  } catch (const std::runtime_error& error) {
    return error.what();
  }
  return "no error";
}

TEST(FileCamera, NamesTheFileAndFrameThatIsBad) {
  const std::filesystem::path dir = test::scratch_folder() / "bad";
  std::filesystem::create_directories(dir);
  cv::imwrite((dir / "00001v.png").string(), cv::Mat(24, 32, CV_8UC3, cv::Scalar::all(5)));
  cv::imwrite((dir / "00002v.png").string(), cv::Mat(20, 32, CV_8UC3, cv::Scalar::all(5)));
  EXPECT_NE(configure_error(dir).find("00002v.png: frame 2 is 32x20"), std::string::npos)
      << configure_error(dir);
  std::ofstream(dir / "00002v.png", std::ios::trunc) << "not a png";
  EXPECT_NE(configure_error(dir).find("00002v.png: frame 2: cannot decode"), std::string::npos)
      << configure_error(dir);
  cv::imwrite((dir / "00002v.png").string(), cv::Mat(24, 32, CV_8UC3, cv::Scalar::all(5)));
  std::ofstream(dir / timestamps_file_name) << "100\nabc\n";
  EXPECT_NE(configure_error(dir).find("timestamps.txt:2: \"abc\" is not a timestamp"),
            std::string::npos)
      << configure_error(dir);
  std::ofstream(dir / timestamps_file_name) << "100\n";
  EXPECT_NE(configure_error(dir).find("timestamps.txt: 1 timestamps for 2 images"),
            std::string::npos)
      << configure_error(dir);
  EXPECT_NE(configure_error(dir / "absent").find("absent"), std::string::npos);
}

// Replay holds a folder decoded in memory; one that would not fit its bound is refused, pointing
// at a raw container, rather than decoded until memory runs out.
TEST(FileCamera, AFolderTooLongToHoldDecodedIsRefused) {
  const std::filesystem::path dir = test::scratch_folder() / "long";
  std::filesystem::create_directories(dir);
  for (const char* name : {"00001v.png", "00002v.png", "00003v.png"})
    cv::imwrite((dir / name).string(), cv::Mat(24, 32, CV_8UC3, cv::Scalar::all(5)));
  constexpr std::size_t frame = 32 * 24 * 3;
  EXPECT_EQ(ImageFolderFrames(dir, 0, 3 * frame).frames(), 3u);
  try {
    ImageFolderFrames too_long(dir, 0, 3 * frame - 1);
    ADD_FAILURE() << "three frames held in room for two";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("3 frames of 32x24 are more than"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("FILE.rgbtraw` makes a raw container"), std::string::npos)
        << e.what();
  }
}

// A PNG's header claiming 100000x100000 pixels, with no pixels behind it: refused before OpenCV
// would allocate for it, naming the file and the frame. Timestamps beyond 2^60 ns too.
TEST(FileCamera, RefusesAnImageClaimingAHugeSizeAndAnAbsurdTimestamp) {
  const std::filesystem::path dir = test::scratch_folder() / "huge";
  std::filesystem::create_directories(dir);
  cv::imwrite((dir / "00001v.png").string(), cv::Mat(24, 32, CV_8UC3, cv::Scalar::all(5)));
  cv::imwrite((dir / "00002v.png").string(), cv::Mat(24, 32, CV_8UC3, cv::Scalar::all(5)));
  std::ofstream(dir / timestamps_file_name) << "100\n9223372036854775807\n";
  EXPECT_NE(configure_error(dir).find("timestamps.txt:2: timestamp 9223372036854775807 ns is "
                                      "outside 0 to 2^60 ns"),
            std::string::npos)
      << configure_error(dir);
  std::filesystem::remove(dir / timestamps_file_name);
  {
    std::fstream png(dir / "00002v.png", std::ios::in | std::ios::out | std::ios::binary);
    png.seekp(16);
    png.write("\x00\x01\x86\xa0\x00\x01\x86\xa0", 8);  // IHDR: 100000 x 100000
  }
  EXPECT_NE(configure_error(dir).find("00002v.png: claims 100000x100000 pixels, each side "
                                      "at most 16384"),
            std::string::npos)
      << configure_error(dir);
}

TEST(FileCamera, ParsesFaultsAndNamesABadKey) {
  const FileCameraFaults f = parse_faults("drop_every=4,stall_ms=12.5,seed=9,flat_field_ms=500");
  EXPECT_EQ(f.drop_every, 4);
  EXPECT_DOUBLE_EQ(f.stall_ms, 12.5);
  EXPECT_EQ(f.seed, 9u);
  EXPECT_DOUBLE_EQ(f.flat_field_ms, 500.0);
  EXPECT_EQ(parse_faults("").drop_every, 0);
  try {
    parse_faults("drop_evry=3");
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("unknown fault \"drop_evry\""), std::string::npos);
  }
  try {
    parse_faults("stall_ms=soon");
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("\"stall_ms\": \"soon\" is not a number"),
              std::string::npos);
  }
}

// Two cameras at one rate on one clock expose together, frame for frame, as a replay's two bands.
TEST(FileCamera, TwoOfThemExposeFrameForFrame) {
  const std::filesystem::path seq = sequence();
  rt::VirtualClock clock;
  FileCamera visible(at_fps(200.0), clock);
  FileCamera infrared(at_fps(200.0), clock);
  visible.configure(source(seq / "visible"));
  infrared.configure(source(seq / "infrared"));
  visible.start();
  infrared.start();
  CameraFrame v;
  CameraFrame i;
  int pairs = 0;
  while (visible.next(far_off, v) == NextStatus::frame &&
         infrared.next(far_off, i) == NextStatus::frame) {
    EXPECT_EQ(v.sequence, i.sequence);
    EXPECT_EQ(v.timestamp_ns, i.timestamp_ns);
    ++pairs;
  }
  EXPECT_EQ(pairs, 12);
}

}  // namespace
}  // namespace rgbt::drivers
