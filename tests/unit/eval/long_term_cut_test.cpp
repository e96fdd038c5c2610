// Long-term cuts of a generated RGB-T sequence: the truth is absent exactly while the target is
// hidden, in both bands; the occluder is the background beside the target; the view that pans
// away leaves the target out of it and brings it back; a cut that does not fit, or that would
// write over a sequence, is refused.
#include "eval/long_term_cut.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "base/image_folder.h"
#include "eval/box_file.h"
#include "eval/synthetic_sequence.h"
#include "tests/unit/test_data.h"

namespace rgbt::eval {
namespace {

namespace fs = std::filesystem;

fs::path generated() {
  const fs::path folder = test::scratch_folder() / "cut-source";
  if (!fs::exists(folder / "init.txt")) {
    SyntheticSequenceSpec spec;
    spec.frames = 60;
    write_synthetic_sequence(folder, spec);
  }
  return folder;
}

fs::path cut_of(const char* name, const LongTermCut& cut) {
  const fs::path out = test::scratch_folder() / name;
  fs::remove_all(out);
  write_long_term_cut(generated(), out, cut);
  return out;
}

// Frames 21–30 (0-based 20–29) hidden in both bands, and the target there `margin` frames
// before and after.
void expect_hidden_from_21_to_30(const fs::path& out, std::size_t margin) {
  for (const char* band : {"visible.txt", "infrared.txt"}) {
    const std::vector<Box> truth = read_truth_boxes(out / band);
    ASSERT_EQ(truth.size(), 60u) << band;
    for (std::size_t f = 0; f < truth.size(); ++f) {
      const bool hidden = f >= 20 && f < 30;
      const bool seen = f + margin < 20 || f >= 30 + margin;
      if (hidden || seen) {
        EXPECT_EQ(is_valid(truth[f]), seen) << band << " frame " << f + 1;
      }
    }
  }
}

TEST(LongTermCut, AnOcclusionHidesTheTargetUnderTheBackgroundBesideIt) {
  const fs::path out = cut_of("cut-occlusion", {CutKind::occlusion, 20, 10});
  expect_hidden_from_21_to_30(out, 0);
  // Frame 25: the box grown by a quarter each side holds the pixels of the frame beside it.
  const Box target = read_truth_boxes(generated() / "visible.txt")[24];
  const cv::Mat source =
      cv::imread((generated() / "visible" / base::rgbt234_image_name(25, "v")).string());
  const cv::Mat cut = cv::imread((out / "visible" / base::rgbt234_image_name(25, "v")).string());
  ASSERT_EQ(cut.size(), source.size());
  const cv::Rect hidden(static_cast<int>(std::lround(target.x - 1 - target.w / 4)),
                        static_cast<int>(std::lround(target.y - 1 - target.h / 4)),
                        static_cast<int>(std::lround(target.w * 1.5)),
                        static_cast<int>(std::lround(target.h * 1.5)));
  const cv::Rect inside = hidden & cv::Rect({0, 0}, source.size());
  EXPECT_GT(cv::norm(cut(inside), source(inside), cv::NORM_L1), 0.0) << "the target is still there";
  bool beside = false;
  for (const cv::Point shift : {cv::Point{inside.width, 0}, cv::Point{-inside.width, 0},
                                cv::Point{0, inside.height}, cv::Point{0, -inside.height}}) {
    const cv::Rect patch = inside + shift;
    if ((patch & cv::Rect({0, 0}, source.size())) != patch) continue;
    beside = beside || cv::norm(cut(inside), source(patch), cv::NORM_L1) == 0.0;
  }
  EXPECT_TRUE(beside);
  // A frame outside the cut is the source's.
  const cv::Mat before = cv::imread((out / "visible" / base::rgbt234_image_name(11, "v")).string());
  EXPECT_EQ(
      cv::norm(before,
               cv::imread((generated() / "visible" / base::rgbt234_image_name(11, "v")).string()),
               cv::NORM_L1),
      0.0);
}

TEST(LongTermCut, AnExitPansTheViewAwayFromTheTargetAndBack) {
  const fs::path out = cut_of("cut-exit", {CutKind::exit, 20, 10});
  // On the pan the target may leave the view before the hidden frames and come back after them.
  expect_hidden_from_21_to_30(out, pan_frames);
  const cv::Mat frame = cv::imread((out / "infrared" / base::rgbt234_image_name(1, "i")).string());
  EXPECT_EQ(frame.cols, 128);
  EXPECT_EQ(frame.rows, 96);
  // Followed before and after: the box is in the view, whole.
  for (const std::size_t f : {5u, 45u}) {
    const Box seen = read_truth_boxes(out / "visible.txt")[f];
    const Box source = read_truth_boxes(generated() / "visible.txt")[f];
    EXPECT_NEAR(seen.w, source.w, 1e-9) << f;
    EXPECT_GE(seen.x, 1.0);
    EXPECT_LE(seen.x + seen.w, 129.0);
  }
}

TEST(LongTermCut, ACutBeyondTheSequenceIsRefusedNamingIt) {
  try {
    cut_of("cut-refused", {CutKind::occlusion, 55, 10});
    FAIL() << "a cut past the last frame was written";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cut-source: a cut of frames 56 to 65"), std::string::npos)
        << e.what();
  }
}

TEST(LongTermCut, NeverWritesOverAFolderThatHoldsSomething) {
  const fs::path source = generated();
  const auto before = fs::last_write_time(source / "visible.txt");
  EXPECT_THROW(write_long_term_cut(source, source, {CutKind::occlusion, 20, 10}),
               std::invalid_argument);
  EXPECT_EQ(fs::last_write_time(source / "visible.txt"), before);
}

}  // namespace
}  // namespace rgbt::eval
