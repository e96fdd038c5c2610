// A session folder judged from its files: complete frames, what lies past them, the names that
// are no frame, and a reader taking only the complete frames of an image folder.
#include "rig/session_folder.h"

#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "base/image_folder.h"
#include "drivers/camera/recorded_frames.h"
#include "tests/unit/test_data.h"

namespace rgbt::app {

// The tests reach the rooms the application assembles.
using namespace rig;
namespace {
namespace fs = std::filesystem;

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary) << text;
}

// A session of `frames` complete frames, 4x2 pixels each.
fs::path session(int frames) {
  const fs::path folder = test::scratch_folder() / "session";
  fs::remove_all(folder);
  fs::create_directories(folder / "visible");
  fs::create_directories(folder / "infrared");
  std::string lines;
  for (int k = 1; k <= frames; ++k) {
    cv::imwrite((folder / "visible" / base::rgbt234_image_name(k, "v")).string(),
                cv::Mat(2, 4, CV_8UC3, cv::Scalar(k, k, k)));
    cv::imwrite((folder / "infrared" / base::rgbt234_image_name(k, "i")).string(),
                cv::Mat(2, 4, CV_8UC1, cv::Scalar(k)));
    lines += std::to_string(k * 1000) + "\n";
  }
  for (const char* file : session_text_files) write_text(folder / file, lines);
  std::string tracker;
  for (int k = 1; k <= frames; ++k) tracker += "0.9000,0.6000,0.4000\n";
  write_text(folder / session_text_files[tracker_record], tracker);
  write_text(folder / "session.yaml", std::string(session_yaml_header) + "\nframes: 3\n");
  return folder;
}

TEST(SessionFolder, FramesPastTheCompleteOnesAreNamedWhateverTheirNumber) {
  const fs::path folder = session(3);
  EXPECT_TRUE(is_session(folder));
  EXPECT_FALSE(read_session(folder).interrupted());
  // Frame 100000 is named with six digits, as the recorder names it.
  fs::copy_file(folder / "visible/00001v.png", folder / "visible/100000v.png");
  const SessionContents contents = read_session(folder);
  EXPECT_EQ(contents.complete, 3u);
  EXPECT_EQ(contents.left_out(), "visible/100000v.png");
}

TEST(SessionFolder, ANameNoCaptureWritesIsRefused) {
  for (const char* name : {"00000v.png", "0001v.png", "00001i.png", "cover.png"}) {
    const fs::path folder = session(3);
    fs::copy_file(folder / "visible/00001v.png", folder / "visible" / name);
    EXPECT_THROW(read_session(folder), std::runtime_error) << name;
  }
}

TEST(SessionFolder, TheTrackerRecordCountsLikeTheOtherLinesAndMayPredateTheSession) {
  const fs::path folder = session(3);
  write_text(folder / "tracker.txt", "0.9,0.6,0.4\n0.8,0.5,0.5\n");
  SessionContents contents = read_session(folder);
  EXPECT_EQ(contents.complete, 2u);
  EXPECT_EQ(contents.left_out(),
            "1 line of visible/timestamps.txt, 1 line of infrared/timestamps.txt, 1 line of "
            "turntable.txt, 1 line of visible.txt, 1 line of infrared.txt, visible/00003v.png, "
            "infrared/00003i.png");
  // A session recorded before tracker.txt existed reads as its five other files say.
  fs::remove(folder / "tracker.txt");
  contents = read_session(folder);
  EXPECT_FALSE(contents.has_tracker_record);
  EXPECT_EQ(contents.complete, 3u);
  EXPECT_FALSE(contents.interrupted());
  // Lines with the tracker's state after the three numbers (captures since the states) read too,
  // beside the older lines of three.
  write_text(folder / "tracker.txt", "0.9,0.6,0.4,tracking\n0.9,0.6,0.4\n0.1,0.6,0.4,lost\n");
  EXPECT_EQ(read_session(folder).complete, 3u);
  for (const char* line : {"0.9,0.6", "0.9;0.6;0.4", "0.9,0.6,0.4,1", "0.9,,0.4", "high,0.6,0.4",
                           "0.9,0.6,0.4,tracking,", "0.9,0.6,0.4,Lost"}) {
    write_text(folder / "tracker.txt", std::string("0.9,0.6,0.4\n") + line + "\n0.9,0.6,0.4\n");
    try {
      read_session(folder);
      ADD_FAILURE() << line << " was read";
    } catch (const std::runtime_error& refused) {
      EXPECT_NE(std::string(refused.what()).find("tracker.txt:2"), std::string::npos)
          << refused.what();
      EXPECT_NE(std::string(refused.what()).find("(confidence,r_visible,r_infrared[,state])"),
                std::string::npos)
          << refused.what();
    }
  }
}

TEST(SessionFolder, AReaderTakesOnlyTheFirstFramesAndTheirTimestamps) {
  const fs::path folder = session(3);
  write_text(folder / "visible/timestamps.txt", "1000\n2000\n3000\n40");  // torn past frame 2
  EXPECT_THROW(drivers::ImageFolderFrames{folder / "visible"}, std::runtime_error);
  const drivers::ImageFolderFrames first(folder / "visible", 2);
  ASSERT_EQ(first.frames(), 2u);
  EXPECT_EQ(first.timestamp_ns(1), 2000);
  EXPECT_EQ(first.frame(1)[0], 2);  // frame 2's pixels
}

}  // namespace
}  // namespace rgbt::app
