// The sequence maker, the runner's two protocols and the OpenCV baselines on generated and real
// data.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>

#include "app/tracking_job.h"
#include "eval/box_file.h"
#include "eval/metrics.h"
#include "eval/sequence_images.h"
#include "eval/sequence_run.h"
#include "eval/synthetic_sequence.h"
#include "tests/unit/test_data.h"

namespace rgbt::eval {
namespace {

using Kind = ResultRow::Kind;

std::string bytes_of(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::filesystem::path synthetic(const std::string& name, std::uint32_t seed = 1) {
  const std::filesystem::path folder = test::scratch_folder() / name;
  SyntheticSequenceSpec spec;
  spec.frames = 60;
  spec.seed = seed;
  write_synthetic_sequence(folder, spec);
  return folder;
}

// Replays a fixed list of boxes, so the reset protocol's bookkeeping can be checked exactly.
class ScriptedTracker final : public Tracker {
 public:
  explicit ScriptedTracker(std::vector<Box> boxes) : boxes_(std::move(boxes)) {}
  Modalities uses() const override { return {true, false}; }
  void init(const FrameSet&, const Box&) override { ++inits; }
  TrackResult update(const FrameSet&) override {
    return {boxes_[next_++ % boxes_.size()], 1.0, TrackState::tracking};
  }
  int inits = 0;

 private:
  std::vector<Box> boxes_;
  std::size_t next_ = 0;
};

TEST(SyntheticSequence, IsByteIdenticalForTheSameSpec) {
  const std::filesystem::path a = synthetic("a");
  const std::filesystem::path b = synthetic("b");
  const SequenceFiles files = find_sequence_files(a);
  ASSERT_EQ(files.visible.size(), 60u);
  ASSERT_EQ(files.infrared.size(), 60u);
  for (const char* text : {"visible.txt", "infrared.txt", "init.txt"}) {
    EXPECT_EQ(bytes_of(a / text), bytes_of(b / text)) << text;
  }
  for (std::size_t i : {0u, 30u, 59u}) {
    EXPECT_EQ(bytes_of(files.visible[i]), bytes_of(b / "visible" / files.visible[i].filename()));
    EXPECT_EQ(bytes_of(files.infrared[i]), bytes_of(b / "infrared" / files.infrared[i].filename()));
  }
  // The seed varies the scene and the noise; the path follows from the size and the length.
  EXPECT_NE(bytes_of(files.visible[0]),
            bytes_of(synthetic("c", 2) / "visible" / files.visible[0].filename()));
}

// --zoom grows (or shrinks) the target geometrically on top of the gentle swing: over 40 frames
// at 1.5%/frame the box is 1.015^39 = 1.79 times the swing-only box, whatever the swing.
TEST(SyntheticSequence, ZoomScalesTheTargetGeometrically) {
  SyntheticSequenceSpec spec;
  spec.frames = 40;
  spec.width = 640;
  spec.height = 480;
  const std::filesystem::path plain = test::scratch_folder() / "zoom-1";
  write_synthetic_sequence(plain, spec);
  for (const double zoom : {1.015, 0.985}) {
    spec.zoom = zoom;
    const std::filesystem::path zoomed = test::scratch_folder() / ("zoom-" + std::to_string(zoom));
    write_synthetic_sequence(zoomed, spec);
    const std::vector<Box> a = read_boxes(plain / "visible.txt");
    const std::vector<Box> b = read_boxes(zoomed / "visible.txt");
    ASSERT_EQ(a.size(), 40u);
    ASSERT_EQ(b.size(), 40u);
    EXPECT_NEAR(b[0].w, a[0].w, 1.0);
    const double expected = std::pow(zoom, 39);
    // Whole-pixel silhouettes: a pixel either side of the box.
    EXPECT_NEAR(b[39].w / a[39].w, expected, 2.0 / a[39].w) << zoom;
    EXPECT_NEAR(b[39].h / a[39].h, expected, 2.0 / a[39].h) << zoom;
  }
  spec.zoom = 0.0;
  EXPECT_THROW(write_synthetic_sequence(test::scratch_folder() / "zoom-0", spec),
               std::invalid_argument);
}

TEST(SyntheticSequence, BoxesLieInsideTheFrameAndInfraredIsOffset) {
  const std::filesystem::path folder = synthetic("seq");
  Protocol protocol = Protocol::gtot;
  const std::optional<SequenceTruth> truth = load_sequence_truth(folder, protocol);
  ASSERT_TRUE(truth);
  EXPECT_EQ(protocol, Protocol::rgbt234);
  ASSERT_EQ(truth->frames(), 60u);
  const FrameSet first = decode_frame(find_sequence_files(folder), 0);
  for (std::size_t i = 0; i < truth->frames(); ++i) {
    const Box& v = truth->visible[i];
    EXPECT_GE(v.x, 1.0);
    EXPECT_LE(v.x + v.w - 1.0, first.visible.cols);
    EXPECT_LE(v.y + v.h - 1.0, first.visible.rows);
    EXPECT_DOUBLE_EQ(truth->infrared[i].x - v.x, SyntheticSequenceSpec{}.infrared_dx);
  }
}

TEST(SequenceRun, WithoutResetsStartsFromTheGivenBox) {
  ScriptedTracker tracker({{5, 5, 10, 10}});
  const FrameSet frame;
  const SequenceRun run = run_without_resets(
      tracker, [&](std::size_t) -> const FrameSet& { return frame; }, 4, {1, 1, 10, 10});
  ASSERT_EQ(run.rows.size(), 4u);
  EXPECT_EQ(run.rows[0].box, (Box{1, 1, 10, 10}));
  EXPECT_EQ(run.rows[3].box, (Box{5, 5, 10, 10}));
  EXPECT_EQ(run.step_ms.size(), 4u);
}

TEST(SequenceRun, ResetProtocolMarksTheFailureSkipsFourFramesAndReinitialises) {
  const SequenceTruth truth{"t", {}, std::vector<Box>(12, Box{1, 1, 10, 10}), {}};
  // Frames 1, 2 on target; frame 3 off target (failure); after re-initialisation on target.
  ScriptedTracker tracker({{1, 1, 10, 10}, {1, 1, 10, 10}, {50, 50, 10, 10}, {1, 1, 10, 10}});
  const FrameSet frame;
  const SequenceRun run = run_with_resets(
      tracker, [&](std::size_t) -> const FrameSet& { return frame; }, 12, {1, 1, 10, 10}, truth);
  const std::vector<Kind> expected = {Kind::initialised, Kind::box,     Kind::box,
                                      Kind::failure,     Kind::skipped, Kind::skipped,
                                      Kind::skipped,     Kind::skipped, Kind::initialised,
                                      Kind::box,         Kind::box,     Kind::box};
  ASSERT_EQ(run.rows.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(run.rows[i].kind, expected[i]) << i;
  EXPECT_EQ(run.failures, 1);
  EXPECT_EQ(tracker.inits, 2);
}

TEST(SequenceRun, TimingSummaryUsesTheNearestRankPercentile) {
  std::vector<double> steps(100, 1.0);
  steps[99] = 50.0;
  steps[98] = 20.0;
  const StepTiming t = summarise_timing(steps);
  EXPECT_DOUBLE_EQ(t.p99_ms, 20.0);
  EXPECT_DOUBLE_EQ(t.mean_ms, 168.0 / 100.0);
}

double success_score(const app::TrackingOutcome& outcome) {
  std::vector<Box> boxes;
  for (const ResultRow& row : outcome.run.rows) boxes.push_back(row.box);
  const FrameMeasures m = measure_frames(outcome.protocol, *outcome.truth, boxes);
  return score_sequence(outcome.protocol, count_hits(outcome.protocol, m)).sr;
}

app::TrackingOutcome track(const std::string& tracker, const std::filesystem::path& sequence,
                           bool reset = false) {
  app::TrackingJob job;
  job.tracker = tracker;
  job.sequence = sequence;
  job.reset_protocol = reset;
  return app::run_tracking_job(job);
}

TEST(Baselines, CsrtFamilyFollowsTheTargetOfAGeneratedRgbtSequence) {
  const std::filesystem::path folder = synthetic("seq");
  for (const char* tracker : {"csrt", "csrt-t", "csrt-rgbt", "csrt-fused"}) {
    const app::TrackingOutcome outcome = track(tracker, folder);
    EXPECT_EQ(outcome.run.rows.size(), 60u) << tracker;
    EXPECT_GT(success_score(outcome), 0.5) << tracker;
  }
}

TEST(Baselines, KcfHoldsItsBoxWhenThePeakIsUnderTheDetectionThreshold) {
  app::TrackingJob job;
  job.tracker = "kcf-rgbt";
  job.sequence = synthetic("seq");
  job.max_frames = 20;
  job.options.kcf_detect_threshold = 1.01f;  // no response peak reaches it
  const app::TrackingOutcome held = app::run_tracking_job(job);
  for (const ResultRow& row : held.run.rows) EXPECT_EQ(row.box, held.run.rows.front().box);
  job.options.kcf_detect_threshold = 0.0f;
  const app::TrackingOutcome moving = app::run_tracking_job(job);
  EXPECT_NE(moving.run.rows.back().box, moving.run.rows.front().box);
}

TEST(Baselines, ResetRunsWriteATrajectory) {
  const app::TrackingOutcome outcome = track("kcf-t", synthetic("seq"), true);
  EXPECT_TRUE(is_trajectory(outcome.run.rows));
  EXPECT_EQ(outcome.run.rows.front().kind, Kind::initialised);
  EXPECT_NE(app::score_members_json(outcome).find("\"eao\":"), std::string::npos);
}

TEST(Baselines, CsrtFollowsTheCarOfVot15Car1) {
  RGBT_REQUIRE_SHARED_DATA(car, "sequences/vot15_car1");
  const app::TrackingOutcome outcome = track("csrt", car);
  ASSERT_EQ(outcome.run.rows.size(), 252u);
  EXPECT_GT(success_score(outcome), 0.6);
}

TEST(Baselines, AThermalTrackerRefusesAVisibleOnlySequence) {
  RGBT_REQUIRE_SHARED_DATA(car, "sequences/vot15_car1");
  try {
    track("csrt-t", car);
    FAIL() << "csrt-t ran without infrared images";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("needs infrared"), std::string::npos) << error.what();
  }
}

TEST(Baselines, AFusionTrackerRunsOnTheModalityThatExists) {
  RGBT_REQUIRE_SHARED_DATA(car, "sequences/vot15_car1");
  app::TrackingJob job;
  job.tracker = "kcf-rgbt";
  job.sequence = car;
  job.max_frames = 30;
  EXPECT_EQ(app::run_tracking_job(job).run.rows.size(), 30u);
}

TEST(Baselines, ACorruptFrameIsNamed) {
  const std::filesystem::path folder = synthetic("seq");
  const SequenceFiles files = find_sequence_files(folder);
  std::ofstream(files.visible[10], std::ios::trunc) << "not an image";
  try {
    track("csrt", folder);
    FAIL() << "a corrupt frame was tracked";
  } catch (const std::exception& error) {
    EXPECT_NE(std::string(error.what()).find(files.visible[10].filename().string()),
              std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace rgbt::eval
