// The file-backed camera: serving, pacing, looping, drop faults, 16-bit thermal, bad files, and
// pairing two of them.
#include "drivers/camera/image_folder_camera.h"

#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "drivers/camera/frame_pairing.h"
#include "rt/monotonic_clock.h"
#include "tests/unit/test_data.h"
#include "tracker/eval/synthetic_sequence.h"

namespace rgbt::drivers {
namespace {

std::int64_t in_ms(double ms) { return rt::monotonic_ns() + static_cast<std::int64_t>(ms * 1e6); }

std::filesystem::path sequence(int frames = 12) {
  const std::filesystem::path folder = test::scratch_folder() / "seq";
  eval::SyntheticSequenceSpec spec;
  spec.frames = frames;
  eval::write_synthetic_sequence(folder, spec);
  return folder;
}

CameraConfig folder(const std::filesystem::path& path) {
  CameraConfig c;
  c.device = path.string();
  return c;
}

TEST(ImageFolderCamera, ServesTheDecodedImagesInOrder) {
  const std::filesystem::path seq = sequence();
  ImageFolderCamera camera({0.0});
  camera.configure(folder(seq / "visible"));
  EXPECT_EQ(camera.granted().format, PixelFormat::bgr24);
  EXPECT_EQ(camera.granted().width, 320);
  camera.start();
  CameraFrame frame;
  for (std::uint64_t k = 0; k < 12; ++k) {
    ASSERT_EQ(camera.next(in_ms(100), frame), NextStatus::frame);
    EXPECT_EQ(frame.sequence, k);
    if (k == 5) {
      const cv::Mat expected = cv::imread((seq / "visible" / "00006v.png").string());
      EXPECT_EQ(std::memcmp(frame.data, expected.data, frame.bytes), 0);
    }
  }
  EXPECT_EQ(camera.next(in_ms(100), frame), NextStatus::lost);
}

TEST(ImageFolderCamera, PacesFramesAtTheNominalRate) {
  ImageFolderCamera camera({100.0});
  camera.configure(folder(sequence() / "infrared"));
  EXPECT_EQ(camera.granted().format, PixelFormat::grey);
  camera.start();
  CameraFrame frame;
  ASSERT_EQ(camera.next(in_ms(50), frame), NextStatus::frame);
  const std::int64_t first = frame.timestamp_ns;
  ASSERT_EQ(camera.next(in_ms(50), frame), NextStatus::frame);
  EXPECT_EQ(frame.timestamp_ns - first, 10'000'000);
  // A deadline before the next frame is due: a timeout, and the frame still comes after.
  EXPECT_EQ(camera.next(in_ms(0.5), frame), NextStatus::timeout);
  EXPECT_EQ(camera.next(in_ms(50), frame), NextStatus::frame);
  EXPECT_EQ(camera.counters().timed_out, 1u);
}

TEST(ImageFolderCamera, LoopsAndDropsOnDemand) {
  ImageFolderCamera camera({0.0, true, 3});
  camera.configure(folder(sequence() / "infrared"));
  camera.start();
  CameraFrame frame;
  std::vector<std::uint64_t> sequences;
  for (int k = 0; k < 20; ++k) {
    ASSERT_EQ(camera.next(in_ms(100), frame), NextStatus::frame);
    sequences.push_back(frame.sequence);
  }
  EXPECT_EQ(sequences[0], 0u);
  EXPECT_EQ(sequences[2], 3u);       // frame 2 (the 3rd) dropped
  EXPECT_EQ(sequences.back(), 28u);  // 20 frames kept out of 0..28, 9 dropped between
  EXPECT_EQ(camera.counters().dropped, 9u);
}

TEST(ImageFolderCamera, Serves16BitThermalAsY16) {
  const std::filesystem::path dir = test::scratch_folder() / "raw";
  std::filesystem::create_directories(dir);
  for (int k = 0; k < 3; ++k) {
    cv::imwrite((dir / ("0000" + std::to_string(k) + "i.png")).string(),
                cv::Mat(24, 32, CV_16UC1, cv::Scalar(1000 + 500 * k)));
  }
  ImageFolderCamera camera({0.0});
  camera.configure(folder(dir));
  EXPECT_EQ(camera.granted().format, PixelFormat::y16);
  camera.start();
  CameraFrame frame;
  ASSERT_EQ(camera.next(in_ms(100), frame), NextStatus::frame);
  std::uint16_t value = 0;
  std::memcpy(&value, frame.data, 2);
  EXPECT_EQ(value, 1000);
}

TEST(ImageFolderCamera, NamesTheFileThatChangesSizeOrCannotBeRead) {
  const std::filesystem::path dir = test::scratch_folder() / "bad";
  std::filesystem::create_directories(dir);
  cv::imwrite((dir / "00001v.png").string(), cv::Mat(24, 32, CV_8UC3, cv::Scalar::all(5)));
  cv::imwrite((dir / "00002v.png").string(), cv::Mat(20, 32, CV_8UC3, cv::Scalar::all(5)));
  ImageFolderCamera camera;
  try {
    camera.configure(folder(dir));
    FAIL();
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("00002v.png: frame 2 is 32x20"), std::string::npos)
        << error.what();
  }
  std::ofstream(dir / "00002v.png", std::ios::trunc) << "not a png";
  try {
    camera.configure(folder(dir));
    FAIL();
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("00002v.png: frame 2: cannot decode"),
              std::string::npos)
        << error.what();
  }
  EXPECT_THROW(camera.configure(folder(dir / "absent")), std::runtime_error);
}

TEST(ImageFolderCamera, TwoOfThemPairFrameForFrame) {
  const std::filesystem::path seq = sequence();
  ImageFolderCamera visible({200.0});
  ImageFolderCamera infrared({200.0});
  visible.configure(folder(seq / "visible"));
  infrared.configure(folder(seq / "infrared"));
  visible.start();
  infrared.start();
  FramePairer pairer(2'000'000);
  CameraFrame v;
  CameraFrame i;
  int pairs = 0;
  while (visible.next(in_ms(100), v) == NextStatus::frame &&
         infrared.next(in_ms(100), i) == NextStatus::frame) {
    pairer.push_visible({v.timestamp_ns, v.sequence, v.slot});
    pairer.push_infrared({i.timestamp_ns, i.sequence, i.slot});
    while (const auto pair = pairer.next()) {
      EXPECT_EQ(pair->visible.sequence, pair->infrared.sequence);
      ++pairs;
    }
  }
  while (pairer.next(true)) ++pairs;
  EXPECT_EQ(pairs, 12);
}

}  // namespace
}  // namespace rgbt::drivers
