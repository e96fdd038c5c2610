// The official toolkits' figures on real published results, reproduced to four decimals.
#include <gtest/gtest.h>

#include <fstream>

#include "base/input_error.h"
#include "eval/report.h"
#include "tests/unit/test_data.h"

namespace rgbt::eval {
namespace {

TrackerReport score(const std::filesystem::path& dataset_dir, const std::string& tracker) {
  const Dataset dataset = load_dataset(dataset_dir);
  return score_tracker(
      dataset, load_tracker_results(tracker, dataset_dir / "results" / tracker, dataset, false));
}

double per_sequence(const TrackerReport& report, const std::string& name, double Score::*metric) {
  for (const auto& [sequence, s] : report.per_sequence) {
    if (sequence == name) return s.*metric;
  }
  ADD_FAILURE() << "no sequence " << name;
  return 0.0;
}

TEST(ReferenceScores, AdrnetOnRgbt234) {
  RGBT_REQUIRE_SHARED_DATA(data, "rgbt234");
  const TrackerReport r = score(data, "ADRNet");
  ASSERT_TRUE(r.overall);
  EXPECT_EQ(r.sequences, 234u);
  EXPECT_EQ(r.overall->frames, 116649u);
  EXPECT_NEAR(r.overall->pr, 0.8067, 5e-5);
  EXPECT_NEAR(r.overall->sr, 0.5695, 5e-5);
  const struct {
    const char* name;
    double mpr, msr;
  } expected[] = {{"afterrain", 1.000000, 0.737127}, {"baby", 0.433991, 0.233326},
                  {"car3", 0.998004, 0.461933},      {"orangeman1", 0.998913, 0.774172},
                  {"kite2", 0.544670, 0.204677},     {"dog11", 0.517241, 0.329502}};
  for (const auto& e : expected) {
    EXPECT_NEAR(per_sequence(r, e.name, &Score::pr), e.mpr, 5e-7) << e.name;
    EXPECT_NEAR(per_sequence(r, e.name, &Score::sr), e.msr, 5e-7) << e.name;
  }
  EXPECT_EQ(r.attributes.size(), 12u);
  EXPECT_GT(r.attributes.at("LI").sequences, 0u);
}

TEST(ReferenceScores, ManetPlusPlusAndCatOnGtot) {
  RGBT_REQUIRE_SHARED_DATA(data, "gtot");
  const TrackerReport manet = score(data, "MANet++");
  EXPECT_EQ(manet.overall->frames, 7850u);
  EXPECT_NEAR(manet.overall->pr, 0.9006, 5e-5);
  EXPECT_NEAR(manet.overall->sr, 0.7227, 5e-5);
  const TrackerReport cat = score(data, "CAT");  // 8-number corner rows
  EXPECT_NEAR(cat.overall->pr, 0.8885, 5e-5);
  EXPECT_NEAR(cat.overall->sr, 0.7166, 5e-5);
}

TEST(ReferenceScores, MfdimpOnLasher) {
  RGBT_REQUIRE_SHARED_DATA(data, "lasher");
  const TrackerReport r = score(data, "mfDiMP");
  EXPECT_EQ(r.sequences, 245u);
  EXPECT_NEAR(r.overall->pr, 0.4470, 5e-5);
  EXPECT_NEAR(r.overall->npr, 0.3946, 5e-5);
  EXPECT_NEAR(r.overall->sr, 0.3434, 5e-5);
}

// A result folder with one sequence's file cut short and another's missing.
std::filesystem::path damaged_results(const std::filesystem::path& data) {
  const std::filesystem::path folder = test::scratch_folder() / "damaged";
  std::filesystem::copy(data / "results" / "MANet++", folder);
  std::filesystem::remove(folder / "MANet++_BlackCar.txt");
  std::ofstream(folder / "MANet++_BlueCar.txt") << "1 2 3 4\n";
  return folder;
}

TEST(ReferenceScores, MissingAndShortResultsAreNamedOrSkippedWhenAllowed) {
  RGBT_REQUIRE_SHARED_DATA(data, "gtot");
  const Dataset dataset = load_dataset(data);
  const std::filesystem::path folder = damaged_results(data);
  try {
    load_tracker_results("x", folder, dataset, false);
    FAIL() << "a missing result must be an error";
  } catch (const base::InputError& error) {
    EXPECT_NE(std::string(error.what()).find("BlackCar"), std::string::npos) << error.what();
  }
  const TrackerResults partial = load_tracker_results("x", folder, dataset, true);
  ASSERT_EQ(partial.skipped.size(), 2u);
  EXPECT_EQ(partial.skipped[0].sequence, "BlackCar");
  EXPECT_NE(partial.skipped[1].reason.find("too few rows"), std::string::npos);
  EXPECT_EQ(score_tracker(dataset, partial).sequences, 48u);
}

TEST(ReferenceScores, ASequenceListChoosesAndOrdersTheSequences) {
  RGBT_REQUIRE_SHARED_DATA(data, "rgbt234");
  const std::filesystem::path list = test::scratch_folder() / "two.txt";
  std::ofstream(list) << "kite2\r\nafterrain\n\n";
  DatasetOptions options;
  options.sequences = list;
  const Dataset dataset = load_dataset(data, options);
  EXPECT_EQ(dataset.protocol, Protocol::rgbt234);
  ASSERT_EQ(dataset.sequences.size(), 2u);
  EXPECT_EQ(dataset.sequences[0].name, "kite2");
  EXPECT_EQ(dataset.sequences[0].visible.size(), 1623u);
  EXPECT_EQ(dataset.sequences[0].infrared.size(), 1622u);
}

TEST(ReferenceScores, LayoutsAreDetected) {
  RGBT_REQUIRE_SHARED_DATA(data, "lasher");
  EXPECT_EQ(load_dataset(data).protocol, Protocol::lasher);
  EXPECT_EQ(load_dataset(data.parent_path() / "gtot").protocol, Protocol::gtot);
  // A protocol that does not match the files names the file it looked for.
  DatasetOptions options;
  options.protocol = Protocol::gtot;
  try {
    load_dataset(data, options);
    FAIL() << "LasHeR files were read as GTOT";
  } catch (const base::InputError& error) {
    EXPECT_NE(std::string(error.what()).find("groundTruth_v.txt"), std::string::npos)
        << error.what();
  }
}

TEST(ReferenceScores, JsonCarriesTheRequestedKeys) {
  RGBT_REQUIRE_SHARED_DATA(data, "gtot");
  const std::string json = to_json(Protocol::gtot, {score(data, "CAT")});
  for (const char* key :
       {"\"protocol\":\"gtot\"", "\"name\":\"CAT\"", "\"sequences\":50", "\"frames\":7850",
        "\"pr\":", "\"sr\":", "\"per_sequence\":{\"BlackCar\":"}) {
    EXPECT_NE(json.find(key), std::string::npos) << key;
  }
}

}  // namespace
}  // namespace rgbt::eval
