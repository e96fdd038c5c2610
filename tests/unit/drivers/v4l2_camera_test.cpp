// The real V4L2 backend against the fake device: negotiation, streaming, each misbehaviour, and
// recovery; plus a real /dev/video* when there is one.
#include "drivers/camera/v4l2_camera.h"

#include <gtest/gtest.h>
#include <linux/videodev2.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <thread>
#include <vector>

#include "drivers/camera/counts_camera.h"
#include "drivers/camera/fake_v4l2_io.h"
#include "drivers/camera/v4l2_devices.h"
#include "rig/hardware_rig.h"
#include "rt/monotonic_clock.h"

namespace rgbt::drivers {
namespace {

constexpr const char* device = "/dev/video-fake";

std::int64_t in_ms(int ms) { return rt::monotonic_ns() + static_cast<std::int64_t>(ms * 1e6); }

CameraConfig config(int width = 640, int height = 480, PixelFormat format = PixelFormat::yuyv) {
  CameraConfig c;
  c.device = device;
  c.width = width;
  c.height = height;
  c.format = format;
  return c;
}

std::uint32_t number_of(const CameraFrame& frame) {
  std::uint32_t number = 0;
  std::memcpy(&number, frame.data, sizeof number);
  return number;
}

// Grabs `count` frames, releasing each; returns the fake's frame numbers delivered.
std::vector<std::uint32_t> grab(V4l2Camera& camera, int count) {
  std::vector<std::uint32_t> numbers;
  CameraFrame frame;
  for (int attempts = 0; static_cast<int>(numbers.size()) < count && attempts < 10 * count;
       ++attempts) {
    if (camera.next(in_ms(50), frame) != NextStatus::frame) continue;
    numbers.push_back(number_of(frame));
    camera.release(frame);
  }
  return numbers;
}

TEST(V4l2Camera, ReadsBackWhatTheDriverAdjusted) {
  FakeV4l2Faults faults;
  faults.width_multiple = 16;
  faults.line_padding = 64;
  faults.max_buffers = 3;
  FakeV4l2Io io(device, faults);
  V4l2Camera camera(io);
  CameraConfig asked = config(650, 480);
  asked.buffers = 6;
  camera.configure(asked);
  EXPECT_EQ(camera.granted().width, 640);
  EXPECT_EQ(camera.bytes_per_line(), 640u * 2 + 64);
  EXPECT_EQ(camera.image_size(), (640u * 2 + 64) * 480);
  EXPECT_EQ(camera.granted().buffers, 3);
  camera.start();
  CameraFrame frame;
  ASSERT_EQ(camera.next(in_ms(100), frame), NextStatus::frame);
  EXPECT_EQ(frame.stride, 640u * 2 + 64);
}

// vivid grants at most 25 fps at 640x480 when 30 are asked: what S_PARM returns is the rate.
TEST(V4l2Camera, ReadsBackTheRateTheDriverGrantsAndWarnsWhenTheLoopOutpacesIt) {
  FakeV4l2Io io(device);
  V4l2Camera camera(io);
  CameraConfig asked = config();
  asked.fps = 60;
  camera.configure(asked);
  EXPECT_EQ(camera.granted().fps, 30);  // the fastest it lists
  EXPECT_EQ(rig::slow_camera_warning(asked, camera.granted(), 33'333'333), "");
  asked.fps = 25;
  camera.configure(asked);
  EXPECT_EQ(camera.granted().fps, 15);
  EXPECT_EQ(rig::slow_camera_warning(asked, camera.granted(), 33'333'333),
            std::string(device) +
                ": the driver grants 15 fps at 640x480, not the 25 asked: some of the loop's "
                "cycles find no new frame");
  EXPECT_EQ(rig::slow_camera_warning(asked, camera.granted(), 66'666'667), "");
}

// vivid lists Y16_BE, whose code has bit 31 set: the listing names it as v4l2-ctl does, in ASCII.
TEST(V4l2Devices, NamesABigEndianFormatWithoutItsFlagBit) {
  EXPECT_EQ(fourcc_text(V4L2_PIX_FMT_Y16_BE), "Y16 -BE");
  EXPECT_EQ(fourcc_text(V4L2_PIX_FMT_Y16), "Y16 ");
  FakeV4l2Io io(device);
  const std::vector<DeviceDescription> devices = describe_devices(io, {device});
  ASSERT_EQ(devices.size(), 1u);
  bool listed = false;
  for (const FormatDescription& format : devices[0].formats) {
    listed = listed || format.fourcc == "Y16 -BE";
    for (const char c : format.fourcc + format.description)
      EXPECT_TRUE(c >= ' ' && c <= '~') << format.fourcc << ": not printable ASCII";
  }
  EXPECT_TRUE(listed);
}

TEST(V4l2Camera, RefusesADriverThatGrantsOneBuffer) {
  FakeV4l2Faults faults;
  faults.max_buffers = 1;
  FakeV4l2Io io(device, faults);
  V4l2Camera camera(io);
  try {
    camera.configure(config());
    FAIL() << "one buffer was accepted";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("granted 1 buffers"), std::string::npos)
        << error.what();
  }
  EXPECT_EQ(io.open_descriptors(), 0);
}

// A driver that grants lines shorter than its pixels, or an odd width for YUYV's pixel pairs,
// would have every conversion read past its buffer: refused at negotiation, naming what it granted.
TEST(V4l2Camera, RefusesAFormatNoFrameOfWhichCouldBeRead) {
  FakeV4l2Faults short_lines;
  short_lines.line_padding = -8;
  FakeV4l2Io io(device, short_lines);
  V4l2Camera camera(io);
  try {
    camera.configure(config());
    FAIL() << "lines shorter than the pixels were accepted";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(
        std::string(error.what())
            .find("VIDIOC_S_FMT granted lines of 1272 bytes, shorter than 640 pixels of YUYV"),
        std::string::npos)
        << error.what();
  }
  EXPECT_EQ(io.open_descriptors(), 0);
  FakeV4l2Io odd_io(device);
  V4l2Camera odd(odd_io);
  try {
    odd.configure(config(641, 480));
    FAIL() << "an odd YUYV width was accepted";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("an odd width, 641x480, for YUYV"), std::string::npos)
        << error.what();
  }
}

TEST(V4l2Camera, NamesAMissingDevice) {
  FakeV4l2Io io(device);
  V4l2Camera camera(io);
  CameraConfig wrong = config();
  wrong.device = "/dev/video-absent";
  try {
    camera.configure(wrong);
    FAIL();
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("/dev/video-absent: cannot open"), std::string::npos);
  }
}

TEST(V4l2Camera, StreamsFramesInOrderWithMonotonicTimestamps) {
  FakeV4l2Io io(device);
  V4l2Camera camera(io);
  camera.configure(config());
  camera.start();
  CameraFrame frame;
  std::int64_t last = 0;
  for (std::uint64_t k = 0; k < 10; ++k) {
    ASSERT_EQ(camera.next(in_ms(100), frame), NextStatus::frame);
    EXPECT_EQ(frame.sequence, k);
    EXPECT_EQ(number_of(frame), k + 1);
    EXPECT_GE(frame.timestamp_ns, last);
    last = frame.timestamp_ns;
    camera.release(frame);
  }
  EXPECT_EQ(camera.counters().delivered, 10u);
  EXPECT_EQ(camera.counters().dropped, 0u);
  EXPECT_FALSE(camera.stamped_at_dequeue());
  camera.stop();
  EXPECT_EQ(io.open_descriptors(), 0);
  EXPECT_EQ(io.mapped_buffers(), 0);
}

TEST(V4l2Camera, DropsAndCountsShortAndErrorFlaggedFrames) {
  FakeV4l2Faults faults;
  faults.short_frame_every = 3;
  faults.error_flag_every = 4;
  FakeV4l2Io io(device, faults);
  V4l2Camera camera(io);
  camera.configure(config());
  camera.start();
  const std::vector<std::uint32_t> numbers = grab(camera, 8);
  // Frames 3, 4, 6, 8, 9 and 12 are bad: the good ones are 1 2 5 7 10 11 13 14.
  EXPECT_EQ(numbers, (std::vector<std::uint32_t>{1, 2, 5, 7, 10, 11, 13, 14}));
  EXPECT_EQ(camera.counters().dropped, 6u);
}

TEST(V4l2Camera, CountsASequenceJumpAsDrops) {
  FakeV4l2Faults faults;
  faults.sequence_jump_at = 5;
  faults.sequence_jump = 3;
  FakeV4l2Io io(device, faults);
  V4l2Camera camera(io);
  camera.configure(config());
  camera.start();
  CameraFrame frame;
  std::vector<std::uint64_t> sequences;
  std::vector<bool> after_gap;
  for (int k = 0; k < 6; ++k) {
    ASSERT_EQ(camera.next(in_ms(100), frame), NextStatus::frame);
    sequences.push_back(frame.sequence);
    after_gap.push_back((frame.flags & frame_flags::after_gap) != 0);
    camera.release(frame);
  }
  EXPECT_EQ(sequences, (std::vector<std::uint64_t>{0, 1, 2, 3, 7, 8}));
  EXPECT_EQ(after_gap, (std::vector<bool>{false, false, false, false, true, false}));
  EXPECT_EQ(camera.counters().dropped, 3u);
}

TEST(V4l2Camera, DetectsADriverThatNeverSetsSequence) {
  FakeV4l2Faults faults;
  faults.never_set_sequence = true;
  FakeV4l2Io io(device, faults);
  V4l2Camera camera(io);
  camera.configure(config());
  camera.start();
  CameraFrame frame;
  for (std::uint64_t k = 0; k < 5; ++k) {
    ASSERT_EQ(camera.next(in_ms(100), frame), NextStatus::frame);
    EXPECT_EQ(frame.sequence, k);
    camera.release(frame);
  }
  EXPECT_TRUE(camera.sequence_unreliable());
}

// A reader that falls behind gets the frames its buffers took then, stamped a period apart; the
// frames that then found every buffer full are dropped, as a driver drops them, and counted.
TEST(V4l2Camera, StampsAFrameWhenItsCaptureEndedAndDropsThoseThatFoundNoBuffer) {
  FakeV4l2Faults faults;
  faults.paced = true;
  FakeV4l2Io io(device, faults);
  V4l2Camera camera(io);
  camera.configure(config());
  camera.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const std::int64_t caught_up = rt::monotonic_ns();
  const auto buffers = static_cast<std::size_t>(camera.granted().buffers);
  CameraFrame frame;
  std::vector<std::int64_t> stamps;
  while (stamps.size() <= buffers) {
    ASSERT_EQ(camera.next(in_ms(100), frame), NextStatus::frame);
    stamps.push_back(frame.timestamp_ns);
    camera.release(frame);
  }
  for (std::size_t k = 1; k < buffers; ++k)
    EXPECT_NEAR(static_cast<double>(stamps[k] - stamps[k - 1]), 33.333333e6, 1e3) << "frame " << k;
  EXPECT_GE(stamps[buffers], caught_up);  // into the first buffer queued again
  EXPECT_GE(camera.counters().dropped, 4u);
}

TEST(V4l2Camera, StampsAtDequeueWhenTimestampsAreNotMonotonic) {
  FakeV4l2Faults faults;
  faults.realtime_timestamps = true;
  FakeV4l2Io io(device, faults);
  V4l2Camera camera(io);
  camera.configure(config());
  camera.start();
  CameraFrame frame;
  const std::int64_t before = in_ms(0);
  ASSERT_EQ(camera.next(in_ms(100), frame), NextStatus::frame);
  EXPECT_TRUE(camera.stamped_at_dequeue());
  EXPECT_NE(frame.flags & frame_flags::stamped_at_dequeue, 0u);
  EXPECT_GE(frame.timestamp_ns, before);
  EXPECT_LE(frame.timestamp_ns, in_ms(0));
}

TEST(V4l2Camera, ReportsPollTimeoutsAndCarriesOn) {
  FakeV4l2Faults faults;
  faults.poll_timeout_every = 2;
  FakeV4l2Io io(device, faults);
  V4l2Camera camera(io);
  camera.configure(config());
  camera.start();
  EXPECT_EQ(grab(camera, 4), (std::vector<std::uint32_t>{1, 2, 3, 4}));
  EXPECT_EQ(camera.counters().timed_out, 2u);
}

TEST(V4l2Camera, RetriesThroughAnEintrStorm) {
  FakeV4l2Faults faults;
  faults.eintr_storm = 5;
  FakeV4l2Io io(device, faults);
  V4l2Camera camera(io);
  camera.configure(config());
  camera.start();
  EXPECT_EQ(grab(camera, 5).size(), 5u);
  EXPECT_EQ(camera.counters().errored, 0u);
}

TEST(V4l2Camera, ReopensWithBackOffAfterTheDeviceIsUnplugged) {
  FakeV4l2Faults faults;
  faults.unplug_at = 4;
  faults.replug_after_opens = 2;
  FakeV4l2Io io(device, faults);
  V4l2Camera camera(io);
  camera.configure(config());
  camera.start();
  CameraFrame frame;
  int lost = 0;
  int frames = 0;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (frames < 6 && std::chrono::steady_clock::now() < give_up) {
    const NextStatus status = camera.next(in_ms(20), frame);
    if (status == NextStatus::lost) {
      ++lost;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      continue;
    }
    if (status != NextStatus::frame) continue;
    ++frames;
    camera.release(frame);
  }
  EXPECT_EQ(frames, 6);
  EXPECT_GT(lost, 0);
  EXPECT_EQ(camera.counters().reopened, 1u);
  EXPECT_GE(camera.counters().errored, 1u);
}

// A 256 × 192 core that sends a picture above its counts in one YUYV frame of 256 × 384: the
// device is asked for that frame, and the camera hands on its lower half as Y16 frames of the
// band's size, giving each frame back to the device whole (else the stream would run dry).
// A 256 × 192 band of this format, its counts below a picture.
CameraConfig counts_below(PixelFormat format) {
  CameraConfig band = config(256, 192, format);
  band.packing = FramePacking::counts_below_picture;
  return band;
}

TEST(CountsBelowPicture, AsksForTwiceTheHeightInYuyvAndDeliversTheLowerHalfAsY16) {
  FakeV4l2Io io(device);
  V4l2Camera whole(io);
  CountsBelowPictureCamera camera(whole);
  camera.configure(counts_below(PixelFormat::y16));
  EXPECT_EQ(whole.granted().format, PixelFormat::yuyv);
  EXPECT_EQ(whole.granted().height, 384);
  EXPECT_EQ(camera.granted().format, PixelFormat::y16);
  EXPECT_EQ(camera.granted().width, 256);
  EXPECT_EQ(camera.granted().height, 192);
  camera.start();
  CameraFrame frame;
  for (std::uint32_t k = 1; k <= 12; ++k) {  // three times the device's buffers
    ASSERT_EQ(camera.next(in_ms(100), frame), NextStatus::frame) << "frame " << k;
    EXPECT_EQ(frame.format, PixelFormat::y16);
    EXPECT_EQ(frame.height, 192);
    EXPECT_EQ(frame.stride, 512u);
    EXPECT_EQ(frame.bytes, 512u * 192u);
    // The fake numbers each frame in its first bytes and fills the rest with the number's low
    // byte: the counts below read (k & 0xff) · 257, the picture above starts with k.
    std::uint16_t count = 0;
    std::memcpy(&count, frame.data, sizeof count);
    EXPECT_EQ(count, (k & 0xffu) * 257u) << "frame " << k;
    CameraFrame picture = frame;
    picture.data -= 512u * 192u;
    EXPECT_EQ(number_of(picture), k);
    camera.release(frame);
  }
  camera.stop();
}

TEST(CountsBelowPicture, RefusesABandThatIsNotY16NamingTheDevice) {
  FakeV4l2Io io(device);
  V4l2Camera whole(io);
  CountsBelowPictureCamera camera(whole);
  try {
    camera.configure(counts_below(PixelFormat::grey));
    ADD_FAILURE() << "an 8-bit band was taken for counts";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(device), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("Y16"), std::string::npos) << e.what();
  }
}

TEST(V4l2Camera, CapturesFromARealDeviceWhenThereIsOne) {
  std::string found;
  for (int n = 0; n < 8 && found.empty(); ++n) {
    const std::string path = "/dev/video" + std::to_string(n);
    if (std::filesystem::exists(path)) found = path;
  }
  if (found.empty()) GTEST_SKIP() << "no /dev/video* on this machine (load vivid to run this)";
  LinuxV4l2Io io;
  V4l2Camera camera(io);
  CameraConfig c = config();
  c.device = found;
  camera.configure(c);
  camera.start();
  CameraFrame frame;
  ASSERT_EQ(camera.next(in_ms(2000), frame), NextStatus::frame);
  EXPECT_GT(frame.bytes, 0u);
}

}  // namespace
}  // namespace rgbt::drivers
