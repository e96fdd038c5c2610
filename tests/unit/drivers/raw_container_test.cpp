// The raw frame container: round trip with padded lines and timestamps, a writer cut short,
// and the errors for truncated, foreign and inconsistent files.
#include "drivers/camera/raw_container.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <limits>
#include <vector>

#include "drivers/camera/file_camera.h"
#include "tests/unit/test_data.h"

namespace rgbt::drivers {
namespace {

// A 10×4 Y16 layout with 4 bytes of padding per line, as a driver might set it.
const FrameLayout thermal{10, 4, PixelFormat::y16, 24};

std::vector<std::uint8_t> frame_filled(std::uint8_t value) {
  return std::vector<std::uint8_t>(thermal.frame_bytes(), value);
}

std::filesystem::path written(std::size_t frames, bool timestamps, bool finish = true) {
  const std::filesystem::path file = test::scratch_folder() / "thermal.rgbtraw";
  RawContainerWriter writer(file, thermal, timestamps, 8.7);
  for (std::size_t k = 0; k < frames; ++k) {
    writer.append(frame_filled(static_cast<std::uint8_t>(k + 1)).data(),
                  1'000'000 + static_cast<std::int64_t>(k) * 111'000'000);
  }
  if (finish) writer.finish();
  return file;
}

std::string open_error(const std::filesystem::path& file) {
  try {
    RawContainer container(file);
  } catch (const std::runtime_error& error) {
    return error.what();
  }
  return "no error";
}

void overwrite(const std::filesystem::path& file, std::streamoff at, const std::string& bytes) {
  std::fstream out(file, std::ios::in | std::ios::out | std::ios::binary);
  out.seekp(at);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

TEST(RawContainer, RoundTripsFramesTimestampsAndLayout) {
  const RawContainer container(written(3, true));
  EXPECT_EQ(container.frames(), 3u);
  EXPECT_EQ(container.layout().width, 10);
  EXPECT_EQ(container.layout().stride, 24u);
  EXPECT_EQ(container.layout().format, PixelFormat::y16);
  EXPECT_DOUBLE_EQ(container.nominal_fps(), 8.7);
  EXPECT_FALSE(container.unfinished());
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(std::memcmp(container.frame(k), frame_filled(static_cast<std::uint8_t>(k + 1)).data(),
                          thermal.frame_bytes()),
              0);
    EXPECT_EQ(container.timestamp_ns(k), 1'000'000 + static_cast<std::int64_t>(k) * 111'000'000);
  }
}

TEST(RawContainer, HoldsFramesWithoutTimestamps) {
  const RawContainer container(written(2, false));
  EXPECT_FALSE(container.has_timestamps());
  EXPECT_EQ(container.frame(1)[0], 2);
}

TEST(RawContainer, AWriterCutShortLeavesItsWholeFrames) {
  const std::filesystem::path file = written(3, true, false);
  // Half of a fourth frame, as a capture killed mid-write leaves it.
  std::ofstream(file, std::ios::app | std::ios::binary) << std::string(50, '\x7f');
  const RawContainer container(file);
  EXPECT_TRUE(container.unfinished());
  EXPECT_EQ(container.frames(), 3u);
  EXPECT_EQ(container.frame(2)[0], 3);
}

TEST(RawContainer, NamesTheFrameCutShort) {
  const std::filesystem::path file = written(3, true);
  std::filesystem::resize_file(file, std::filesystem::file_size(file) - 20);
  EXPECT_NE(open_error(file).find("thermal.rgbtraw: truncated: frame 3 of 3 is cut short"),
            std::string::npos)
      << open_error(file);
}

TEST(RawContainer, RefusesForeignAndInconsistentFiles) {
  const std::filesystem::path file = written(2, true);
  overwrite(file, 0, "GIF89a");
  EXPECT_NE(open_error(file).find("wrong magic"), std::string::npos) << open_error(file);

  written(2, true);
  overwrite(file, 8, std::string("\x02\0\0\0", 4));
  EXPECT_NE(open_error(file).find("container version 2"), std::string::npos) << open_error(file);

  written(2, true);
  overwrite(file, 28, "MJPG");
  EXPECT_NE(open_error(file).find("\"MJPG\" is not a fixed-size raw format"), std::string::npos)
      << open_error(file);

  written(2, true);
  overwrite(file, 24, std::string("\x04\0\0\0", 4));  // stride 4: shorter than a 10-pixel line
  EXPECT_NE(open_error(file).find("line stride 4"), std::string::npos) << open_error(file);

  written(2, true);
  overwrite(file, 64 + 8 + 24 * 4 + 0, std::string(8, '\0'));  // frame 2 stamped at 0
  EXPECT_NE(open_error(file).find("frame 2: timestamp runs backwards"), std::string::npos)
      << open_error(file);

  std::ofstream(file, std::ios::trunc) << "RGBT";
  EXPECT_NE(open_error(file).find("truncated header"), std::string::npos) << open_error(file);
  EXPECT_NE(open_error(file.parent_path() / "absent.rgbtraw").find("cannot open"),
            std::string::npos);
}

std::string le64(std::uint64_t value) {
  std::string bytes(8, '\0');
  for (std::size_t i = 0; i < 8; ++i) bytes[i] = static_cast<char>(value >> (8 * i));
  return bytes;
}

// Records of exactly 1024 bytes: 10 + 2^54 of them multiply to 10 × 1024 modulo 2^64, what the
// file holds, and 2^63 to 0. Both counts are refused, naming the file and the field.
TEST(RawContainer, RefusesAFrameCountWhoseSizeWrapsAround) {
  const FrameLayout grey{32, 32, PixelFormat::grey, 32};
  const std::filesystem::path file = test::scratch_folder() / "wraps.rgbtraw";
  {
    RawContainerWriter writer(file, grey, false, 0.0);
    const std::vector<std::uint8_t> pixels(grey.frame_bytes(), 9);
    for (int k = 0; k < 10; ++k) writer.append(pixels.data(), 0);
    writer.finish();
  }
  for (const std::uint64_t count : {(std::uint64_t{1} << 54) + 10, std::uint64_t{1} << 63}) {
    overwrite(file, 40, le64(count));
    EXPECT_NE(open_error(file).find("wraps.rgbtraw: truncated: frame 11 of " +
                                    std::to_string(count) + " is cut short"),
              std::string::npos)
        << open_error(file);
    EXPECT_NE(open_error(file).find("the frame count is at byte 40"), std::string::npos);
    FileCamera camera;
    CameraConfig config;
    config.device = file.string();
    EXPECT_THROW(camera.configure(config), std::runtime_error);
  }
}

TEST(RawContainer, RefusesFieldsThatWouldReadOutOfPlace) {
  const std::filesystem::path file = written(2, true);
  overwrite(file, 12, std::string("\x41\0\0\0", 4));  // header size 65: frames misaligned
  EXPECT_NE(open_error(file).find("bad header size 65 (byte 12)"), std::string::npos)
      << open_error(file);

  written(2, true);
  overwrite(file, 16, std::string("\xa0\x86\x01\0", 4));  // width 100000
  EXPECT_NE(
      open_error(file).find("bad frame size 100000x4 (bytes 16 and 20): each side 1 to 16384"),
      std::string::npos)
      << open_error(file);

  written(2, true);
  overwrite(file, 24, std::string("\x19\0\0\0", 4));  // stride 25 splits a Y16 pixel
  EXPECT_NE(open_error(file).find("line stride 25 splits a 16-bit pixel"), std::string::npos)
      << open_error(file);

  written(2, true);
  overwrite(file, 64, le64(std::uint64_t{1} << 63));  // frame 1 stamped at a negative time
  EXPECT_NE(open_error(file).find("frame 1: timestamp -9223372036854775808 ns is outside"),
            std::string::npos)
      << open_error(file);
}

// A finished container of no frames is well-formed; a camera has nothing to pace from it.
TEST(RawContainer, AnEmptyRecordingIsRefusedByTheCamera) {
  const std::filesystem::path file = written(0, true);
  EXPECT_EQ(RawContainer(file).frames(), 0u);
  FileCamera camera;
  CameraConfig config;
  config.device = file.string();
  try {
    camera.configure(config);
    FAIL() << "an empty recording was served";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("no frames to serve"), std::string::npos);
  }
}

TEST(RawContainer, ServesThroughTheFileCameraWithoutCopying) {
  const std::filesystem::path file = written(3, true);
  rt::VirtualClock clock;
  FileCameraOptions options;
  options.loop = true;
  FileCamera camera(options, clock);
  CameraConfig config;
  config.device = file.string();
  camera.configure(config);
  EXPECT_EQ(camera.granted().format, PixelFormat::y16);
  EXPECT_EQ(camera.granted().fps, 9);
  camera.start();
  constexpr std::int64_t never = std::numeric_limits<std::int64_t>::max();
  CameraFrame first;
  CameraFrame again;
  ASSERT_EQ(camera.next(never, first), NextStatus::frame);
  for (int k = 0; k < 3; ++k) ASSERT_EQ(camera.next(never, again), NextStatus::frame);
  EXPECT_EQ(first.data, again.data);  // the same mapped bytes, a lap later
  EXPECT_EQ(again.timestamp_ns - first.timestamp_ns, 333'000'000);  // 222 ms span + 111 ms
  EXPECT_EQ(again.stride, 24u);
}

}  // namespace
}  // namespace rgbt::drivers
