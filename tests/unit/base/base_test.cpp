// base/: the JSON text the reports carry byte for byte, the reader's located errors, the
// image-folder listing and the atomic write.
#include <gtest/gtest.h>

#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "base/atomic_file.h"
#include "base/image_folder.h"
#include "base/image_header.h"
#include "base/input_error.h"
#include "base/json.h"
#include "tests/unit/test_data.h"

namespace rgbt::base {
namespace {

std::string error_of(std::string_view text) {
  try {
    parse_json(text, "request.json");
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

// The bytes the CLI tests and the reports' readers compare: integral values without a fraction,
// shortest round-trip digits, null for what is not a number.
TEST(Json, NumbersAreTheShortestRoundTripText) {
  EXPECT_EQ(json_number(1.0), "1");
  EXPECT_EQ(json_number(116649.0), "116649");
  EXPECT_EQ(json_number(0.737127), "0.737127");
  EXPECT_EQ(json_number(51.8), "51.8");
  EXPECT_EQ(json_number(-2.408), "-2.408");
  EXPECT_EQ(json_number(1e-05), "1e-05");
  EXPECT_EQ(json_number(std::numeric_limits<double>::quiet_NaN()), "null");
  EXPECT_EQ(json_number(std::numeric_limits<double>::infinity()), "null");
  // A value nlohmann's own dump writes with 17 digits where these 16 read back the same.
  EXPECT_EQ(json_number(198.8239831444901), "198.8239831444901");
  for (const double value : {0.1, 1.0 / 3.0, 6.02214076e23, 198.8239831444901, -5341.731989857391})
    EXPECT_EQ(parse_json(json_number(value), "n").get<double>(), value);
}

TEST(Json, StringsAreEscapedAsTheReportsAlwaysWereThem) {
  EXPECT_EQ(json_string("tno_duine"), "\"tno_duine\"");
  EXPECT_EQ(json_string("a\"b\\c"), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(json_string("line\nnext\ttab\rret"), "\"line\\nnext\\ttab\\rret\"");
  EXPECT_EQ(json_string(std::string("\x01\x1f", 2)), "\"\\u0001\\u001f\"");
  // nlohmann's short escapes, where the hand-written writer had \u0008 and \u000c: the one
  // change in the bytes, and both read back the same.
  EXPECT_EQ(json_string("\b\f"), "\"\\b\\f\"");
  EXPECT_EQ(json_string("caf\xc3\xa9"), "\"caf\xc3\xa9\"");  // UTF-8 kept as it is
  EXPECT_EQ(json_string("bad\xff"), "\"bad\xef\xbf\xbd\"");  // invalid UTF-8: U+FFFD
  EXPECT_EQ(parse_json(json_string("a\"b\\c\n"), "s").get<std::string>(), "a\"b\\c\n");
}

TEST(Json, ParsesADocument) {
  const nlohmann::json j = parse_json(R"({"dx": -2.408, "points": [1, 2], "name": "ccd"})", "c");
  EXPECT_EQ(j["dx"].get<double>(), -2.408);
  EXPECT_EQ(j["points"].size(), 2u);
  EXPECT_EQ(j["name"], "ccd");
}

TEST(Json, ParseErrorsNameTheSourceLineAndColumn) {
  EXPECT_EQ(error_of("{\n  \"a\": 1,\n  \"b\": oops\n}")
                .rfind("request.json:3: column 8: invalid JSON: ", 0),
            0u)
      << error_of("{\n  \"a\": 1,\n  \"b\": oops\n}");
  EXPECT_EQ(error_of("{\"a\": [1, 2").rfind("request.json:1: column ", 0), 0u);
  EXPECT_NE(error_of("").find("invalid JSON"), std::string::npos);
}

TEST(Json, ReadsAFileAndNamesAMissingOne) {
  const std::filesystem::path file = test::scratch_folder() / "stats.json";
  write_file_atomically(file, "{\"cycles\":90}\n");
  EXPECT_EQ(read_json(file)["cycles"], 90);
  EXPECT_THROW(read_json(test::scratch_folder() / "absent.json"), InputError);
}

TEST(AtomicFile, ReplacesTheWholeFileAndLeavesNoTemporary) {
  const std::filesystem::path file = test::scratch_folder() / "sub" / "out.txt";
  write_file_atomically(file, "first");
  write_file_atomically(file, "second");
  std::ifstream in(file);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "second");
  EXPECT_FALSE(std::filesystem::exists(file.string() + ".tmp"));
}

TEST(ImageFolder, ListsImagesByNameLeavingOutHiddenAndOtherFiles) {
  const std::filesystem::path folder = test::scratch_folder();
  for (const char* name : {"00002v.png", "00001v.PNG", "00003v.jpg", ".00004v.png", "notes.txt",
                           "timestamps.txt", "00005v.pgm"})
    std::ofstream(folder / name) << "x";
  std::vector<std::string> names;
  for (const auto& file : image_files_in(folder)) names.push_back(file.filename().string());
  EXPECT_EQ(names,
            (std::vector<std::string>{"00001v.PNG", "00002v.png", "00003v.jpg", "00005v.pgm"}));
}

TEST(ImageHeader, ReadsThePngAndJpegSizeWithoutDecoding) {
  const std::filesystem::path folder = test::scratch_folder();
  for (const char* name : {"a.png", "a.jpg"}) {
    cv::imwrite((folder / name).string(), cv::Mat(24, 40, CV_8UC3, cv::Scalar::all(90)));
    const std::optional<ImageSize> size = image_header_size(folder / name);
    ASSERT_TRUE(size) << name;
    EXPECT_EQ(size->width, 40u) << name;
    EXPECT_EQ(size->height, 24u) << name;
  }
  std::ofstream(folder / "b.png") << "\x89PNG but then nothing";
  EXPECT_FALSE(image_header_size(folder / "b.png"));
  std::ofstream(folder / "c.jpg") << "\xff\xd8\xff\xe0\x00";  // a segment cut short
  EXPECT_FALSE(image_header_size(folder / "c.jpg"));
  EXPECT_FALSE(image_header_size(folder / "absent.png"));
}

TEST(ImageHeader, AnImageClaimingASideOverTheLimitIsRefusedBeforeDecoding) {
  const std::filesystem::path folder = test::scratch_folder();
  cv::imwrite((folder / "a.png").string(), cv::Mat(24, 40, CV_8UC3, cv::Scalar::all(90)));
  EXPECT_NO_THROW(refuse_oversized_image(folder / "a.png"));
  {
    std::fstream png(folder / "a.png", std::ios::in | std::ios::out | std::ios::binary);
    png.seekp(16);
    png.write("\x00\x00\x00\x28\x00\x00\x40\x01", 8);  // IHDR: 40 x 16385
  }
  try {
    refuse_oversized_image(folder / "a.png");
    ADD_FAILURE() << "a 40x16385 header was taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("a.png: claims 40x16385 pixels, each side at most 16384"),
              std::string::npos)
        << e.what();
  }
}

TEST(ImageFolder, AMissingFolderIsAnInputErrorNamingIt) {
  const std::filesystem::path folder = test::scratch_folder() / "absent";
  try {
    image_files_in(folder);
    FAIL() << "listed a missing folder";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()), folder.string() + ": image folder not found");
  }
}

}  // namespace
}  // namespace rgbt::base
