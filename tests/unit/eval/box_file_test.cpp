// Reading and writing box files: separators, corners, VOT codes, and errors that name the line.
#include "eval/box_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "base/input_error.h"
#include "tests/unit/test_data.h"

namespace rgbt::eval {
namespace {

std::filesystem::path write_text(const std::string& name, const std::string& text) {
  const std::filesystem::path file = test::scratch_folder() / name;
  std::ofstream(file) << text;
  return file;
}

std::string error_of(const std::filesystem::path& file) {
  try {
    read_result_rows(file);
  } catch (const base::InputError& error) {
    return error.what();
  }
  return "";
}

TEST(BoxFile, ReadsCommaSpaceAndTabSeparatedRowsWithScientificNotation) {
  const auto file =
      write_text("a.txt", "1,2,3,4\r\n5 6 7 8\n9\t10\t11\t12\n1.5e+02 2E1 3e0 4\n\r\n\n");
  const std::vector<Box> boxes = read_boxes(file);
  ASSERT_EQ(boxes.size(), 4u);
  EXPECT_EQ(boxes[0], (Box{1, 2, 3, 4}));
  EXPECT_EQ(boxes[1], (Box{5, 6, 7, 8}));
  EXPECT_EQ(boxes[2], (Box{9, 10, 11, 12}));
  EXPECT_EQ(boxes[3], (Box{150, 20, 3, 4}));
}

TEST(BoxFile, EightNumbersAreCornersReducedToARoundedBox) {
  const auto file =
      write_text("c.txt", "204.11 155.82 300.31 155.82 300.31 218.47 204.11 218.47\n");
  const std::vector<Box> boxes = read_boxes(file);
  ASSERT_EQ(boxes.size(), 1u);
  // left 204.11 → 204, top 155.82 → 156, width 96.2 → 96, height 62.65 → 63
  EXPECT_EQ(boxes[0], (Box{204, 156, 96, 63}));
}

TEST(BoxFile, NaNRowsAreKeptForTheMetricsToCountAsMisses) {
  const auto file = write_text("n.txt", "NaN,NaN,NaN,NaN\n1,2,3,4\n");
  const std::vector<Box> boxes = read_boxes(file);
  ASSERT_EQ(boxes.size(), 2u);
  EXPECT_FALSE(is_finite(boxes[0]));
}

TEST(BoxFile, RefusesWhatNoToolkitReadsAsADecimalNumberNamingFileAndLine) {
  const std::pair<const char*, const char*> cases[] = {
      {"1,2,3,4\ninf,1,2,3\n", "x.txt:2: unparseable row \"inf,1,2,3\": expected decimal numbers"},
      {"1e309,1,2,3\n", "x.txt:1: row \"1e309,1,2,3\": 1e309 is not a finite number"},
      {"1,2,3,-1e309\n", "x.txt:1: row \"1,2,3,-1e309\": -1e309 is not a finite number"},
      {"0x10,1,2,3\n", "x.txt:1: unparseable row \"0x10,1,2,3\": expected decimal numbers"},
      {"1,2,3,4x\n", "x.txt:1: unparseable row"},
      {"1,2,-3,4\n", "x.txt:1: a negative width or height: -3 x 4"},
      {"1,2,3,4\n1 2\x01 3 4\n", "x.txt:2: unparseable row \"1 2\\x01 3 4\""},
  };
  for (const auto& [text, error] : cases) {
    SCOPED_TRACE(text);
    EXPECT_NE(error_of(write_text("x.txt", text)).find(error), std::string::npos)
        << error_of(write_text("x.txt", text));
  }
}

TEST(BoxFile, NegativeSizesAreReadWhereTheProtocolGivesThemAMeaning) {
  const auto file = write_text("lasher.txt", "-1,-1,-1,-1\n");
  EXPECT_EQ(read_boxes(file, Sizes::any).front(), (Box{-1, -1, -1, -1}));
  EXPECT_THROW(read_boxes(file), base::InputError);
}

TEST(BoxFile, ALeadingByteOrderMarkIsSkipped) {
  const auto file = write_text("bom.txt",
                               "\xEF\xBB\xBF"
                               "1,2,3,4\n");
  EXPECT_EQ(read_boxes(file).front(), (Box{1, 2, 3, 4}));
}

TEST(BoxFile, CornersOutOfOrderAreNamedWithTheLine) {
  const auto file = write_text("c.txt", "1 1 10 10\n20 20 10 30\n");
  try {
    read_corner_boxes(file);
    FAIL() << "took x2 below x1";
  } catch (const base::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("c.txt:2: corners x1 y1 x2 y2 with x2 below x1"),
              std::string::npos)
        << e.what();
  }
}

TEST(BoxFile, CornerGroundTruthBecomesWidthAndHeight) {
  const auto file = write_text("g.txt", "209 155 309 218\n");
  EXPECT_EQ(read_corner_boxes(file).front(), (Box{209, 155, 100, 63}));
}

TEST(BoxFile, VotCodesMakeATrajectory) {
  const auto file = write_text("t.txt", "1\n3,4,5,6\n2\n0\n");
  const std::vector<ResultRow> rows = read_result_rows(file);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_TRUE(is_trajectory(rows));
  EXPECT_EQ(rows[0].kind, ResultRow::Kind::initialised);
  EXPECT_EQ(rows[2].kind, ResultRow::Kind::failure);
  EXPECT_EQ(rows[3].kind, ResultRow::Kind::skipped);
  EXPECT_THROW(read_boxes(file), base::InputError);
}

TEST(BoxFile, AnUnparseableRowIsNamedWithFileAndLine) {
  const auto file = write_text("bad.txt", "1,2,3,4\n1,2,x,4\n");
  const std::string error = error_of(file);
  EXPECT_NE(error.find("bad.txt:2"), std::string::npos) << error;
  EXPECT_NE(error.find("unparseable"), std::string::npos) << error;
}

TEST(BoxFile, AWrongNumberCountIsNamedWithFileAndLine) {
  const std::string error = error_of(write_text("five.txt", "1,2,3,4\n1,2,3,4\n1,2,3,4,5\n"));
  EXPECT_NE(error.find("five.txt:3"), std::string::npos) << error;
  EXPECT_NE(error.find("got 5"), std::string::npos) << error;
}

TEST(BoxFile, ABlankRowBeforeTheEndIsAnError) {
  const std::string error = error_of(write_text("gap.txt", "1,2,3,4\n\n1,2,3,4\n"));
  EXPECT_NE(error.find("gap.txt:2"), std::string::npos) << error;
}

TEST(BoxFile, AMissingFileIsNamed) {
  const std::string error = error_of(test::scratch_folder() / "absent.txt");
  EXPECT_NE(error.find("absent.txt"), std::string::npos) << error;
}

TEST(BoxFile, WrittenRowsReadBackExactlyAndNoTemporaryRemains) {
  const std::filesystem::path file = test::scratch_folder() / "out" / "seq.txt";
  const std::vector<ResultRow> rows = {{ResultRow::Kind::initialised, {}},
                                       {ResultRow::Kind::box, {10.125, 20.0, 30.3333333333, 1e-7}},
                                       {ResultRow::Kind::failure, {}},
                                       {ResultRow::Kind::skipped, {}}};
  write_result_rows(file, rows);
  const std::vector<ResultRow> back = read_result_rows(file);
  ASSERT_EQ(back.size(), rows.size());
  EXPECT_EQ(back[1].box, rows[1].box);
  EXPECT_EQ(back[2].kind, ResultRow::Kind::failure);
  EXPECT_FALSE(std::filesystem::exists(file.string() + ".tmp"));
}

TEST(BoxFile, TruthWithoutTheTargetIsAbsentInTheBoxLayoutToo) {
  // Zero sizes, a negative size and NaN all mean a frame without the target.
  const auto file = write_text("v.txt", "1,2,3,4\n0,0,0,0\n5,6,-1,4\nNaN,NaN,NaN,NaN\n5,6,0,4\n");
  const std::vector<Box> boxes = read_truth_boxes(file);
  ASSERT_EQ(boxes.size(), 5u);
  EXPECT_EQ(boxes[0], (Box{1, 2, 3, 4}));
  for (std::size_t i = 1; i < boxes.size(); ++i) EXPECT_TRUE(std::isnan(boxes[i].w)) << i;
}

TEST(BoxFile, CornerTruthOfZerosIsAbsent) {
  const auto file = write_text("gz.txt", "0 0 0 0\n209 155 309 218\n");
  const std::vector<Box> boxes = read_corner_boxes(file);
  EXPECT_TRUE(std::isnan(boxes[0].w));
  EXPECT_EQ(boxes[1], (Box{209, 155, 100, 63}));
}

TEST(BoxFile, ConfidencesAreReadBackAndOutOfRangeOnesNamed) {
  const auto file = test::scratch_folder() / "c.txt";
  write_confidences(file, {1.0, 0.25, 0.0});
  EXPECT_EQ(read_confidences(file), (std::vector<double>{1.0, 0.25, 0.0}));
  for (const char* text : {"0.5\n1.5\n", "0.5\n-0.1\n", "0.5\n0.2,0.3\n", "0.5\nNaN\n"}) {
    try {
      read_confidences(write_text("bad.txt", text));
      ADD_FAILURE() << text;
    } catch (const base::InputError& error) {
      EXPECT_NE(std::string(error.what()).find("bad.txt:2: expected one confidence in [0, 1]"),
                std::string::npos)
          << error.what();
    }
  }
}

}  // namespace
}  // namespace rgbt::eval
