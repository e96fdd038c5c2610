// The annotation model without HTTP: keyframe fills, attribute suggestions, cuts and the export.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <opencv2/core.hpp>
#include <optional>
#include <thread>

#include "base/atomic_file.h"
#include "base/input_error.h"
#include "eval/box_file.h"
#include "eval/dataset.h"
#include "eval/sequence_images.h"
#include "eval/synthetic_sequence.h"
#include "operator/annotation/attribute_suggestions.h"
#include "operator/annotation/dataset_export.h"
#include "operator/annotation/keyframe_fill.h"
#include "operator/annotation/sequence_annotation.h"
#include "tests/unit/test_data.h"

namespace rgbt::app {

// The tests reach the rooms the application assembles.
using namespace op;
namespace {
namespace fs = std::filesystem;

TEST(KeyframeFill, InterpolationOnStraightMotionIsExact) {
  // 3 px right, 2 px down and 1 px wider a frame: keyframes 0, 7 and 20, boxes between erased.
  std::vector<Box> truth;
  for (int k = 0; k <= 20; ++k) truth.push_back(Box{10.0 + 3 * k, 40.0 + 2 * k, 30.0 + k, 20.0});
  std::vector<Box> boxes(truth.size(), absent_target());
  for (const std::size_t k : {0u, 7u, 20u}) boxes[k] = truth[k];
  interpolate_between(boxes, 0, 7);
  interpolate_between(boxes, 7, 20);
  EXPECT_EQ(boxes, truth);
}

TEST(KeyframeFill, RefusesKeyframesOutOfOrderPastTheEndOrWithoutABox) {
  std::vector<Box> boxes(10, Box{1, 1, 5, 5});
  boxes[4] = absent_target();
  const auto message = [&boxes](std::size_t first, std::size_t last) {
    try {
      interpolate_between(boxes, first, last);
    } catch (const std::invalid_argument& error) {
      return std::string(error.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message(5, 2), "keyframe 3 is not after keyframe 6");
  EXPECT_EQ(message(0, 10), "keyframe 11 is past the last frame 10");
  EXPECT_EQ(message(4, 9), "keyframe 5 has no box");
}

// Frames of a generated 61-frame sequence whose box centre lies within 2 px of the truth when
// keyframes every 10 frames hold the truth and `fill` sets the frames between them.
fs::path walk_sequence() {
  const fs::path folder = test::scratch_folder() / "walk";
  if (!fs::exists(folder)) eval::write_synthetic_sequence(folder, {.frames = 61});
  return folder;
}

std::size_t frames_within_2px(const std::function<void(std::vector<Box>&, std::size_t)>& fill,
                              std::size_t& total) {
  const std::vector<Box> truth = eval::read_boxes(walk_sequence() / "visible.txt");
  std::vector<Box> boxes(truth.size(), absent_target());
  for (std::size_t k = 0; k < truth.size(); k += 10) boxes[k] = truth[k];
  for (std::size_t k = 0; k + 10 < truth.size(); k += 10) fill(boxes, k);
  std::size_t within = 0;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const Box& b = boxes[k];
    const Box& t = truth[k];
    within += std::hypot(centre_x(b) - centre_x(t), centre_y(b) - centre_y(t)) <= 2;
  }
  total = truth.size();
  return within;
}

std::size_t sgt_fill_within_2px(std::size_t& total) {
  const eval::SequenceFiles files = eval::find_sequence_files(walk_sequence());
  const FrameSource frames = [&files](std::size_t k) { return eval::decode_frame(files, k); };
  return frames_within_2px(
      [&frames](std::vector<Box>& boxes, std::size_t k) {
        track_between(boxes, k, k + 10, frames, "sgt");
      },
      total);
}

// The tracker earns its cost: it lands near the truth on more frames than the straight line.
// Measured: SGT 61 of 61 frames, interpolation 37.
TEST(KeyframeFill, SgtBetweenKeyframesLandsNearTheTruthMoreOftenThanInterpolation) {
  std::size_t total = 0;
  const std::size_t line = frames_within_2px(
      [](std::vector<Box>& boxes, std::size_t k) { interpolate_between(boxes, k, k + 10); }, total);
  const std::size_t sgt = sgt_fill_within_2px(total);
  std::cout << "within 2 px of the truth: SGT fill " << sgt << ", interpolation " << line << " of "
            << total << " frames\n";
  EXPECT_GT(sgt, line);
}

// The occluder crossing the target (0-based frames 39-45) throws the forward run 10-19 px off and
// the backward run started on an occluded keyframe 5-17 px: the fill must outvote the lost run.
// Measured: 61 of 61 (54 of 54 filled frames); the runs blended by distance alone gave 52.
TEST(KeyframeFill, SgtBetweenKeyframesEvery10FramesLandsWithin2PxOn95PercentOfFrames) {
  std::size_t total = 0;
  const std::size_t sgt = sgt_fill_within_2px(total);
  EXPECT_GE(static_cast<double>(sgt) / static_cast<double>(total), 0.95);
}

// The sequences' own truth every 10th frame as keyframes, the frames between filled both ways.
// Returns the mean centre miss, in pixels, over the filled frames that have a true box.
double mean_fill_miss(const fs::path& folder,
                      const std::function<void(std::vector<Box>&, std::size_t)>& fill) {
  eval::Protocol protocol{};
  // The first band's boxes: a thermal-only sequence's are held there too.
  const std::vector<Box> truth = eval::load_sequence_truth(folder, protocol).value().visible;
  std::vector<Box> boxes(truth.size(), absent_target());
  for (std::size_t k = 0; k < truth.size(); k += 10) boxes[k] = truth[k];
  double miss = 0;
  std::size_t filled = 0;
  for (std::size_t k = 0; k + 10 < truth.size(); k += 10) {
    if (!is_valid(truth[k]) || !is_valid(truth[k + 10])) continue;
    fill(boxes, k);
    for (std::size_t j = k + 1; j < k + 10; ++j) {
      if (!is_valid(truth[j])) continue;
      miss += std::hypot(centre_x(boxes[j]) - centre_x(truth[j]),
                         centre_y(boxes[j]) - centre_y(truth[j]));
      ++filled;
    }
  }
  return miss / static_cast<double>(filled);
}

// On real motion, a hand-held or flying camera's as much as the target's, the fill must not
// smooth the tracker away: it misses less than the straight line on average over the nine
// sequences. Measured: 5.1 px against 12.1; the runs blended by distance alone gave 7.0. The fill's
// two constants were chosen on these sequences among others (docs/annotation.md): in-sample.
TEST(KeyframeFill, OnTheSharedRealSequencesSgtMissesLessThanInterpolation) {
  RGBT_REQUIRE_SHARED_DATA(data, "sequences");
  double sgt_sum = 0;
  double line_sum = 0;
  int sequences = 0;
  for (const std::string name :
       {"sequences/vot15_car1", "tno/tno_duine", "tno/tno_tree", "sequences/tir_crowd",
        "sequences/dtb70_surfing06", "sequences/uav_wakeboard3", "sequences/otb_human3",
        "sequences/otb_bird2", "sequences/uav_building5"}) {
    // The bound below is the nine's: without one of them it says nothing.
    const fs::path folder = data.parent_path() / name;
    if (!fs::is_directory(folder))
      GTEST_SKIP() << "shared data " << name << " is not in this checkout";
    const eval::SequenceFiles files = eval::find_sequence_files(folder);
    const FrameSource frames = [&files](std::size_t k) { return eval::decode_frame(files, k); };
    const double sgt = mean_fill_miss(folder, [&frames](std::vector<Box>& boxes, std::size_t k) {
      track_between(boxes, k, k + 10, frames, "sgt");
    });
    const double line = mean_fill_miss(folder, [](std::vector<Box>& boxes, std::size_t k) {
      interpolate_between(boxes, k, k + 10);
    });
    std::cout << name << ": mean miss SGT fill " << sgt << " px, interpolation " << line << " px\n";
    sgt_sum += sgt;
    line_sum += line;
    ++sequences;
  }
  std::cout << "over " << sequences << " sequences: SGT fill " << sgt_sum / sequences
            << " px, interpolation " << line_sum / sequences << " px\n";
  EXPECT_LT(sgt_sum, line_sum);
  EXPECT_LT(sgt_sum / sequences, 6.0) << "the runs blended by distance alone miss 7.0 px";
}

TEST(AttributeSuggestions, AgreeWithTheDefinitionsComputedByHand) {
  // 20x20 boxes (1-based frames); frame 4 jumps 21 px right (FM); frame 6 is 19x20, 380 px
  // (LR), and first over current 20 / sqrt(19·20) = 1.026 is above the paper's one-sided range
  // (SV); frame 8 is 41x41, 20 / 41 = 0.488, below it.
  std::vector<Box> boxes(10, Box{100, 100, 20, 20});
  for (std::size_t k = 3; k < boxes.size(); ++k) boxes[k].x = 121;
  boxes[5].w = 19;
  boxes[7] = Box{111, 90, 41, 41};
  const std::vector<double> table = {12.5, 12.5, 12.5, 12.5001, 13.0, 13.0, 13.0, 13.0, 13.0, 13.0};
  const std::map<std::string, std::size_t> expected = {{"FM", 4}, {"LR", 6}, {"SV", 6}, {"CM", 4}};
  EXPECT_EQ(suggest_attributes(boxes, table), expected);
}

TEST(AttributeSuggestions, ASteadyBoxOnAStillTableSuggestsNothing) {
  // 20 px exactly between centres is not "larger than 20"; 20x20 = 400 px is not below 400.
  std::vector<Box> boxes;
  for (int k = 0; k < 5; ++k) boxes.push_back(Box{100.0 + 20 * k, 100, 20, 20});
  EXPECT_TRUE(suggest_attributes(boxes, std::vector<double>(5, 3.0)).empty());
}

TEST(AttributeSuggestions, LowIlluminationIsTheBoxsMeanLumaUnder50) {
  // A 100x80 frame of grey 200 with a 10x10 patch of BGR (30, 40, 50) at 1-based (21, 11): its
  // luma 0.299·50 + 0.587·40 + 0.114·30 = 41.8. A 20x10 box half on the patch reads
  // (41.8 + 200) / 2 = 120.9.
  cv::Mat frame(80, 100, CV_8UC3, cv::Scalar(200, 200, 200));
  frame(cv::Rect(20, 10, 10, 10)).setTo(cv::Scalar(30, 40, 50));
  EXPECT_NEAR(box_luma(frame, Box{21, 11, 10, 10}), 42, 0.5);
  EXPECT_NEAR(box_luma(frame, Box{21, 11, 20, 10}), 121, 0.5);
  EXPECT_NEAR(box_luma(frame, Box{95, 75, 30, 30}), 200, 0.5) << "the part in the frame";
  EXPECT_TRUE(std::isnan(box_luma(frame, absent_target())));
  const std::vector<Box> boxes(4, Box{100, 100, 20, 20});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(suggest_attributes(boxes, {}, {120.9, nan, 50.0, 49.9}),
            (std::map<std::string, std::size_t>{{"LI", 4}}));
  EXPECT_TRUE(suggest_attributes(boxes, {}, {120.9, nan, 50.0, 51}).empty());
}

TEST(DatasetExport, RefusesBadInputByField) {
  const fs::path folder = test::scratch_folder() / "short";
  eval::write_synthetic_sequence(folder, {.frames = 12});
  const AnnotationSource source = read_annotation_source(folder);
  EXPECT_THROW(
      {
        try {
          cut_sequence(source, 9, 3);
        } catch (const std::invalid_argument& error) {
          EXPECT_STREQ(error.what(), "cut last frame 3 is before its first frame 9");
          throw;
        }
      },
      std::invalid_argument);
  EXPECT_THROW(cut_sequence(source, 1, 13), std::invalid_argument);
  EXPECT_THROW(check_attribute("SC"), std::invalid_argument);
  AnnotatedSequence s = cut_sequence(source, 2, 5);
  s.attributes = {"FM", "fast"};
  EXPECT_THROW(export_dataset(folder.parent_path() / "out", eval::Protocol::rgbt234, source, {s},
                              {"test", "now"}),
               std::invalid_argument);
  EXPECT_FALSE(fs::exists(folder.parent_path() / "out"));
  // The folders leading to an export are made, unless a file stands in the way.
  base::write_file_atomically(folder.parent_path() / "a-file", "");
  const fs::path blocked = folder.parent_path() / "a-file" / "datasets" / "out";
  try {
    export_dataset(blocked, eval::Protocol::rgbt234, source, {cut_sequence(source, 2, 5)},
                   {"test", "now"});
    ADD_FAILURE() << "exported under a file";
  } catch (const base::InputError& error) {
    EXPECT_EQ(std::string(error.what()),
              blocked.parent_path().string() + ": cannot make the folder to export into");
  }
}

// A kill at any moment of an export leaves either no dataset at its folder or the whole one.
TEST(DatasetExport, AKillMidExportLeavesNoPartialDataset) {
  const fs::path root = test::scratch_folder();
  eval::write_synthetic_sequence(root / "source", {.frames = 60});
  const AnnotationSource source = read_annotation_source(root / "source");
  std::vector<AnnotatedSequence> sequences;
  for (std::size_t first = 1; first <= 50; first += 10) {
    sequences.push_back(cut_sequence(source, first, first + 9));
    sequences.back().name = "cut" + std::to_string(first);
  }
  int whole = 0;
  for (int delay_us : {0, 200, 1000, 3000, 10000, 100000}) {
    const fs::path out = root / ("out" + std::to_string(delay_us));
    const pid_t child = fork();
    if (child == 0) {
      try {
        export_dataset(out, eval::Protocol::rgbt234, source, sequences, {"test", "now"});
      } catch (const std::exception&) {
        _exit(1);
      }
      _exit(0);
    }
    std::this_thread::sleep_for(std::chrono::microseconds(delay_us));
    kill(child, SIGKILL);
    waitpid(child, nullptr, 0);
    if (!fs::exists(out)) continue;
    ++whole;
    for (const AnnotatedSequence& s : sequences)
      EXPECT_EQ(eval::read_boxes(out / "gt" / s.name / "visible.txt"), s.visible) << out;
  }
  std::cout << whole << " of 6 killed exports had finished; the others left nothing\n";
  // And one left to finish is whole, in folders it made on its way.
  const fs::path finished = root / "datasets" / "whole";
  export_dataset(finished, eval::Protocol::rgbt234, source, sequences, {"test", "now"});
  for (const AnnotatedSequence& s : sequences)
    EXPECT_EQ(eval::read_boxes(finished / "gt" / s.name / "visible.txt"), s.visible);
}

// A cut of 21 frames of a 320x240 source whose boxes all sit at (1,1), as a fresh session's might.
AnnotatedSequence still_cut() {
  AnnotatedSequence cut;
  cut.name = "walk";
  cut.first = 1;
  cut.last = 21;
  cut.visible.assign(21, Box{1, 1, 10, 10});
  cut.infrared = cut.visible;
  return cut;
}

std::string refusal(const std::function<void()>& call) {
  try {
    call();
  } catch (const std::exception& error) {
    return error.what();
  }
  return "accepted";
}

TEST(SequenceAnnotation, TwoStagesKeyframesFillAdjustAndUndo) {
  SequenceAnnotation a(still_cut(), 320, 240, Band::infrared);
  a.set_keyframe(1, Box{11, 21, 30, 40});
  a.set_keyframe(21, Box{51, 61, 30, 40});
  a.fill(nullptr);
  // Stage one's line in the reliable band, and the other band following it.
  EXPECT_EQ(a.frame(11).infrared, (Box{31, 41, 30, 40}));
  EXPECT_EQ(a.frame(11).visible, (Box{31, 41, 30, 40}));
  a.adjust(11, Box{33, 42, 30, 40});
  EXPECT_TRUE(a.frame(11).adjusted);
  EXPECT_EQ(a.frame(11).visible, (Box{33, 42, 30, 40}));
  EXPECT_EQ(a.frame(11).infrared, (Box{31, 41, 30, 40}));
  // A fill after the adjustment leaves the adjusted band alone.
  a.fill(nullptr);
  EXPECT_EQ(a.frame(11).visible, (Box{33, 42, 30, 40}));
  a.mark_absent(5, true);
  a.tick("CM", true);
  EXPECT_TRUE(std::isnan(a.as_sequence().visible[4].x));
  EXPECT_EQ(a.as_sequence().attributes, std::set<std::string>{"CM"});
  EXPECT_TRUE(a.undo());  // the tick
  EXPECT_TRUE(a.attributes().empty());
  EXPECT_TRUE(a.undo());  // the absent mark
  EXPECT_FALSE(a.frame(5).absent);
  EXPECT_TRUE(a.undo());  // the second fill
  EXPECT_TRUE(a.undo());  // the adjustment
  EXPECT_FALSE(a.frame(11).adjusted);
  EXPECT_EQ(a.frame(11).visible, (Box{31, 41, 30, 40}));
}

// A fill's boxes are kept to 1/100 px, as a capture writes them; a keyframe's stand as drawn.
TEST(SequenceAnnotation, AFilledBoxIsKeptToAHundredthOfAPixel) {
  SequenceAnnotation a(still_cut(), 320, 240, Band::visible);
  a.set_keyframe(1, Box{10.125, 20, 30, 40});
  a.set_keyframe(4, Box{11, 21, 30, 41});  // a third of the way: 10.41666…, 20.3333…
  a.fill(nullptr);
  EXPECT_EQ(a.frame(2).visible, (Box{10.42, 20.33, 30, 40.33}));
  EXPECT_EQ(a.frame(3).infrared, (Box{10.71, 20.67, 30, 40.67}));
  EXPECT_EQ(a.frame(1).visible, (Box{10.125, 20, 30, 40}));
}

TEST(SequenceAnnotation, RefusesBadInputByField) {
  SequenceAnnotation a(still_cut(), 320, 240, Band::visible);
  EXPECT_EQ(refusal([&] {
              a.set_keyframe(3, Box{300, 10, 30, 40});
            }),
            "box: [300.0,10.0,30.0,40.0] does not lie inside the 320x240 frame (1-based x, y)");
  EXPECT_EQ(refusal([&] {
              a.set_keyframe(22, Box{1, 1, 5, 5});
            }),
            "frame: 22 is outside the sequence's frames 1..21");
  EXPECT_EQ(refusal([&] { a.adjust(2, Box{1, 1, 0, 5}); }), "box: [1.0,1.0,0.0,5.0] has no size");
  EXPECT_EQ(refusal([&] { a.fill(nullptr); }), "keyframes: 0 set; a fill needs two or more");
  EXPECT_EQ(refusal([&] { a.tick("SC", true); }),
            "attribute \"SC\" is none of the paper's: NO PO HO LI LR TC DEF FM SV MB CM BC");
  EXPECT_FALSE(a.undo());  // nothing refused was recorded
}

TEST(SequenceAnnotation, SavesAndLoadsAndRefusesABadSaveByField) {
  const fs::path file = test::scratch_folder() / "walk.json";
  SequenceAnnotation a(still_cut(), 320, 240, Band::visible);
  a.set_keyframe(4, Box{11, 21, 30, 40});
  a.adjust(4, Box{12, 21, 30, 40});
  a.mark_absent(9, true);
  a.tick("FM", true);
  a.flag(7, "PO", true);
  a.save(file);
  SequenceAnnotation b(still_cut(), 320, 240, Band::visible);
  b.load(file);
  EXPECT_EQ(b.to_json(), a.to_json());
  EXPECT_EQ(b.frame(7).flags, a.frame(7).flags);
  nlohmann::json broken = a.to_json();
  broken["frames"][3]["infrared"] = {1, 2, 3};
  base::write_file_atomically(file, broken.dump());
  EXPECT_EQ(refusal([&] { b.load(file); }),
            file.string() + ": frames[3].infrared: [1,2,3] is not [x, y, w, h]");
  broken = a.to_json();
  broken["frames"][6]["attributes"] = {"PO", "XX"};
  base::write_file_atomically(file, broken.dump());
  const std::string bad_flag =
      file.string() + ": frames[6].attributes: attribute \"XX\" is none of";
  EXPECT_EQ(refusal([&] { b.load(file); }).substr(0, bad_flag.size()), bad_flag);
  // A save from before per-frame attributes loads with none.
  broken = a.to_json();
  for (nlohmann::json& f : broken["frames"]) f.erase("attributes");
  base::write_file_atomically(file, broken.dump());
  b.load(file);
  EXPECT_EQ(b.frame(7).flags, 0);
}

TEST(SequenceAnnotation, AnAttributeFlaggedOnFramesIsExportedPerFrameAndForTheSequence) {
  SequenceAnnotation a(still_cut(), 320, 240, Band::visible);
  a.flag(3, "PO", true);
  a.flag(4, "PO", true);
  a.flag(4, "FM", true);
  a.flag(4, "FM", false);
  const AnnotatedSequence s = a.as_sequence();
  std::vector<bool> po(21, false);
  po[2] = po[3] = true;
  EXPECT_EQ(s.frame_attributes, (std::map<std::string, std::vector<bool>>{{"PO", po}}));
  EXPECT_EQ(s.attributes, std::set<std::string>{"PO"}) << "a frame showing it, the sequence does";
  EXPECT_TRUE(a.attributes().empty()) << "not ticked for the sequence by hand";
  EXPECT_EQ(a.to_json()["frames"][3]["attributes"], nlohmann::json({"PO"}));
  EXPECT_EQ(refusal([&] { a.flag(22, "PO", true); }),
            "frame: 22 is outside the sequence's frames 1..21");
  EXPECT_EQ(refusal([&] { a.flag(3, "SC", true); }).substr(0, 36),
            "attribute \"SC\" is none of the paper'");
  EXPECT_TRUE(a.undo());  // FM off
  EXPECT_TRUE(a.undo());  // FM on
  EXPECT_TRUE(a.undo());  // frame 4's PO
  std::vector<bool> third_only(21, false);
  third_only[2] = true;
  EXPECT_EQ(a.as_sequence().frame_attributes.at("PO"), third_only);
}

// A kill while saving over and over leaves a file that loads as one of the saved states.
TEST(SequenceAnnotation, AKillMidSaveLosesNothingSaved) {
  const fs::path file = test::scratch_folder() / "walk.json";
  SequenceAnnotation a(still_cut(), 320, 240, Band::visible);
  a.save(file);
  const pid_t child = fork();
  if (child == 0) {
    for (std::size_t k = 1;; k = k % 21 + 1) {
      a.set_keyframe(k, Box{static_cast<double>(k), 1, 10, 10});
      a.save(file);
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  SequenceAnnotation b(still_cut(), 320, 240, Band::visible);
  EXPECT_NO_THROW(b.load(file));
}

TEST(SequenceAnnotation, ReviewListsJumpsAndDisagreeingBands) {
  std::vector<FrameAnnotation> frames(6, FrameAnnotation{Box{10, 10, 20, 20}, Box{10, 10, 20, 20}});
  frames[2].visible = Box{40, 10, 20, 20};  // 30 px from frame 2 (and back at frame 4)
  frames[2].infrared = frames[2].visible;
  frames[5].infrared = Box{25, 10, 20, 20};  // IoU 5·20 / (800 − 100) = 0.14 with the CCD's
  EXPECT_EQ(review_frames(frames), (std::vector<std::size_t>{3, 4, 6}));
  // The tracker's confidence moving by more than 0.5 from one frame to the next, an absent
  // frame included (the tracker's doubt is what marks it): frames 4 and 6, not 2 (exactly 0.5).
  const std::vector<FrameAnnotation> still(
      6, FrameAnnotation{Box{10, 10, 20, 20}, Box{10, 10, 20, 20}});
  std::vector<FrameAnnotation> hidden = still;
  hidden[5].absent = true;
  const std::vector<double> confidence = {1.0, 0.5, 0.6, -0.2, 0.1, 0.9};
  EXPECT_EQ(review_frames(still, confidence), (std::vector<std::size_t>{4, 6}));
  EXPECT_EQ(review_frames(hidden, confidence), (std::vector<std::size_t>{4, 6}));
  EXPECT_TRUE(review_frames(still).empty());
  EXPECT_EQ(suggest_reliable_band({{0.4, 0.6}, {0.45, 0.55}}), Band::infrared);
  EXPECT_EQ(suggest_reliable_band({{0.7, 0.3}}), Band::visible);
}

}  // namespace
}  // namespace rgbt::app
