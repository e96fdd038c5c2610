// The validation layer on the rig's inputs: every bad configuration value, calibration matrix and
// dataset file refused with its file, line and key, and the shipped configurations still valid.
#include <gtest/gtest.h>

#include <fstream>

#include "app/rig_config.h"
#include "base/input_error.h"
#include "calibration/calibration_file.h"
#include "eval/dataset.h"
#include "eval/results.h"
#include "tests/unit/test_data.h"

namespace rgbt {
namespace {

namespace fs = std::filesystem;

fs::path write_text(const std::string& name, const std::string& text) {
  const fs::path file = test::scratch_folder() / name;
  fs::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary) << text;
  return file;
}

// What loading `yaml` as a configuration throws, or "" when it loads.
std::string config_error(const std::string& yaml) {
  try {
    app::load_rig_config(write_text("rig.yaml", yaml));
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

struct BadConfig {
  const char* yaml;
  const char* error;  // after "FILE:"
};

TEST(RigConfigValidation, RefusesEachValueOutOfRangeNamingLineKeyAndRange) {
  const BadConfig cases[] = {
      {"servo: {kp: -5}\n", "1: servo.kp: -5 is outside (0, 100]"},
      {"servo:\n  max_rate_deg_s: -60\n", "2: servo.max_rate_deg_s: -60 is outside (0, 3600]"},
      {"turntable:\n  max_rate_deg_s: 0\n", "2: turntable.max_rate_deg_s: 0 is outside (0, 3600]"},
      {"loop: {skew_ms: -1}\n", "1: loop.skew_ms: -1 is outside [0, 1000]"},
      {"loop:\n  thermal_max_age_ms: 2000\n",
       "2: loop.thermal_max_age_ms: 2000 is outside [0, 1000]"},
      {"sim: {dropout_probability: 1.5}\n",
       "1: sim.dropout_probability: 1.5 is outside [0, 1] (a probability)"},
      {"cameras: {hfov_deg: 0}\n", "1: cameras.hfov_deg: 0 is outside (0, 180) (a pinhole lens)"},
      {"sim: {hfov_deg: 400}\n", "1: sim.hfov_deg: 400 is outside (0, 180)"},
      {"cameras:\n  visible: {fps: 0}\n", "2: cameras.visible.fps: 0 is outside [1, 1000]"},
      {"cameras:\n  infrared:\n    fps: -30\n",
       "3: cameras.infrared.fps: -30 is outside [1, 1000]"},
      {"cameras:\n  visible: {buffers: 100000}\n",
       "2: cameras.visible.buffers: 100000 is outside [2, 32] (2: V4L2 streaming; 32: "
       "VIDEO_MAX_FRAME)"},
      {"loop: {period_ms: .nan}\n", "1: loop.period_ms: \".nan\" is not a finite number"},
      {"loop:\n  period_ms: .inf\n", "2: loop.period_ms: \".inf\" is not a finite number"},
      {"sim: {width: 0}\n", "1: sim.width: 0 is outside [32, 4096]"},
      {"sim: {height: 100000}\n", "1: sim.height: 100000 is outside [32, 4096]"},
      {"loop: {rt: {fifo_priority: 120}}\n", "1: loop.rt.fifo_priority: 120 is outside [0, 99]"},
      {"calibration: {sweep_deg: [0, .inf]}\n",
       "1: calibration.sweep_deg: \".inf\" is not a finite number"},
      {"console: {port: 70000}\n", "1: console.port: 70000 is outside [0, 65535]"},
      {"console:\n  view_fps: 0\n", "2: console.view_fps: 0 is outside (0, 30]"},
      {"console: {view_width: 10}\n", "1: console.view_width: 10 is outside [64, 4096]"},
      {"console: {max_viewers: 0}\n", "1: console.max_viewers: 0 is outside [1, 64]"},
      {"console: {address: 127.0.0.256}\n",
       "1: console.address: \"127.0.0.256\" is not an IPv4 or IPv6 address"},
      {"console: {address: \"::1:\"}\n", "1: console.address: \"::1:\" is not an IPv4 or IPv6"},
      {"console: {cpu: -2}\n", "1: console.cpu: -2 is outside [-1, 1023]"},
      {"console: {jog_rate_deg_s: -1}\n", "1: console.jog_rate_deg_s: -1 is outside (0, 3600]"},
      {"console:\n  token: short\n",
       "2: console.token: 5 characters; at least 16 (a shorter token can be guessed)"},
      {"console: {token: \"with a space in it ok\"}\n",
       "1: console.token: printable ASCII without spaces only"},
      {"console: {read_only_without_token: maybe}\n",
       "1: console.read_only_without_token: \"maybe\" is not true or false"},
      {"console: {prt: 8080}\n", "1: unknown key \"console.prt\""},
      {"cameras:\n  infrared: {packing: counts_above}\n",
       "2: cameras.infrared.packing: \"counts_above\" is not plain or counts_below_picture"},
      {"cameras:\n  visible: {packing: counts_below_picture}\n",
       "2: unknown key \"cameras.visible.packing\""},
  };
  for (const BadConfig& c : cases) {
    SCOPED_TRACE(c.yaml);
    EXPECT_NE(config_error(c.yaml).find(std::string("rig.yaml:") + c.error), std::string::npos)
        << config_error(c.yaml);
  }
}

TEST(RigConfigValidation, RefusesWhatTwoKeysTogetherMakeWrong) {
  const BadConfig cases[] = {
      {"rig: hardware\nstart_box: {x: 600, y: 10, w: 80, h: 80}\n",
       "2: start_box: x 600, y 10, w 80, h 80 does not lie inside the 640x480 frame"},
      {"sim: {width: 320, height: 240}\nstart_box:\n  x: 300\n  y: 10\n  w: 40\n  h: 40\n",
       "3: start_box: x 300, y 10, w 40, h 40 does not lie inside the 320x240 frame"},
      {"cameras:\n  thermal_mapping:\n    low_percentile: 0.9\n    high_percentile: 0.1\n",
       "4: cameras.thermal_mapping: low_percentile (0.9) must be below high_percentile (0.1)"},
      {"cameras:\n  thermal_mapping: {mode: fixed, low: 9000, high: 100}\n",
       "2: cameras.thermal_mapping: low (9000) must be below high (100)"},
      {"cameras:\n  thermal_mapping: {mode: fixed, low_c: 0, high_c: 40}\n",
       "2: cameras.thermal_mapping: low_c and high_c need radiometric counts (counts: kelvin_x100 "
       "or kelvin_x10)"},
      {"cameras:\n  thermal_mapping: {counts: kelvin_x100, low_c: 0, high_c: 40}\n",
       "2: cameras.thermal_mapping: low_c and high_c set a fixed mapping (mode: fixed)"},
      {"cameras:\n  thermal_mapping:\n    mode: fixed\n    counts: kelvin_x100\n    high_c: 40\n",
       "5: cameras.thermal_mapping: low_c and high_c come together"},
      {"cameras:\n  thermal_mapping:\n    mode: fixed\n    counts: kelvin_x100\n    low: 100\n"
       "    low_c: 0\n    high_c: 40\n",
       "6: cameras.thermal_mapping: low and high in counts, or low_c and high_c in degrees: not "
       "both"},
      {"cameras:\n  thermal_mapping: {mode: fixed, counts: kelvin_x100, low_c: 0, high_c: 400}\n",
       "2: cameras.thermal_mapping: 400 C is 67315 counts, outside a 16-bit count"},
      {"cameras:\n  infrared:\n    packing: counts_below_picture\n    format: GREY\n",
       "4: cameras.infrared: packing counts_below_picture carries 16-bit counts: format Y16, not "
       "GREY"},
      {"turntable:\n  soft_max_deg: 90\n  home_angle_deg: 120\n",
       "3: turntable: home_angle_deg must lie within soft_min_deg and soft_max_deg"},
      {"turntable: {soft_max_deg: 20}\ncalibration:\n  sweep_deg: [-8, 0, 30]\n",
       "3: calibration.sweep_deg: 30 lies outside the turntable's soft limits [-170, 20]"},
  };
  for (const BadConfig& c : cases) {
    SCOPED_TRACE(c.yaml);
    EXPECT_NE(config_error(c.yaml).find(std::string("rig.yaml:") + c.error), std::string::npos)
        << config_error(c.yaml);
  }
}

TEST(RigConfigValidation, RefusesARepeatedKeyAndASecondDocument) {
  EXPECT_NE(config_error("loop:\n  period_ms: 33\n  period_ms: 50\n")
                .find("rig.yaml:3: key \"loop.period_ms\" given twice (first on line 2)"),
            std::string::npos);
  EXPECT_NE(config_error("tracker: sgt\ntracker: kcf\n")
                .find("rig.yaml:2: key \"tracker\" given twice (first on line 1)"),
            std::string::npos);
  EXPECT_NE(config_error("tracker: sgt\n---\ntracker: kcf\n")
                .find("rig.yaml:3: a second YAML document: the configuration is one document"),
            std::string::npos)
      << config_error("tracker: sgt\n---\ntracker: kcf\n");
}

TEST(RigConfigValidation, AnUnknownTrackerIsRefusedWithEveryRegisteredNameSgtFirst) {
  const std::string error = config_error("tracker: nosuch\n");
  EXPECT_NE(error.find("rig.yaml:1: tracker: unknown tracker \"nosuch\" (known: sgt, "),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("kcf"), std::string::npos) << error;
}

TEST(RigConfigValidation, BoundsTheFileAndItsLists) {
  std::string sweep = "calibration:\n  sweep_deg: [0";
  for (int i = 0; i < 300; ++i) sweep += ", 0";
  EXPECT_NE(config_error(sweep + "]\n")
                .find("rig.yaml:2: calibration.sweep_deg: a list of 301 items; at most 256"),
            std::string::npos)
      << config_error(sweep + "]\n");
  const std::string large = "# " + std::string(70 * 1024, 'x') + "\n";
  EXPECT_NE(config_error(large).find("rig.yaml: larger than 64 KiB"), std::string::npos);
  try {
    app::load_rig_config("/dev/zero");
    FAIL() << "read /dev/zero";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/zero: cannot read the configuration: not a regular "
                                         "file"),
              std::string::npos)
        << e.what();
  }
}

TEST(RigConfigValidation, TheShippedConfigurationsStayValid) {
  const fs::path config = fs::path(RGBT_SOURCE_DIR) / "config";
  EXPECT_NO_THROW(app::load_rig_config(config / "sim.yaml"));
  EXPECT_NO_THROW(app::load_rig_config(config / "rig.yaml"));
}

// A calibration file as `calibrate` writes one, with its matrix and dx as given.
std::string calibration_text(const std::string& model, const std::string& matrix,
                             const std::string& dx = "2") {
  return "model: " + model + "\nmatrix: " + matrix + "\ndx: " + dx +
         "\ndy: -1\nrms_px: 0.1\nsize: [640, 480]\ncreated: 2026-12-01T00:00:00Z\n"
         "visible_camera: \"a\"\ninfrared_camera: \"b\"\nsoftware_version: \"x\"\npoints: []\n";
}

std::string calibration_error(const std::string& text) {
  try {
    calibration::load_calibration(write_text("calib.yaml", text));
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(CalibrationFileValidation, RefusesANonFiniteSingularOrImplausibleMatrixNamingTheKey) {
  EXPECT_EQ(calibration_error(calibration_text("similarity", "[[1, 0, 2], [0, 1, -1]]")), "");
  const BadConfig cases[] = {
      {"[[.nan, 0, 2], [0, 1, -1]]", "2: matrix: \".nan\" is not a finite number"},
      {"[[1, 0, 2], [0, .inf, -1]]", "2: matrix: \".inf\" is not a finite number"},
      {"[[1e300, 0, 2], [0, 1e300, -1]]",
       "2: matrix: a scale of 1e+300 lies outside [0.01, 100]: a pixel of either camera covers"},
      {"[[1e-5, 0, 2], [0, 1, -1]]", "2: matrix: a scale of 1e-05 lies outside [0.01, 100]"},
      {"[[1, 2, 2], [2, 4, -1]]", "2: matrix: singular: it folds the thermal image onto a line"},
      {"[[0, 0, 2], [0, 0, -1]]", "2: matrix: singular"},
  };
  for (const BadConfig& c : cases) {
    SCOPED_TRACE(c.yaml);
    const std::string error = calibration_error(calibration_text("affine", c.yaml));
    EXPECT_NE(error.find(std::string("calib.yaml:") + c.error), std::string::npos) << error;
  }
  const std::string far =
      calibration_error(calibration_text("translation", "[[1, 0, 1e300], [0, 1, -1]]", "1e300"));
  EXPECT_NE(far.find("calib.yaml:2: matrix: an offset of more than two 640x480 frames"),
            std::string::npos)
      << far;
  const std::string dx =
      calibration_error(calibration_text("similarity", "[[1, 0, 2], [0, 1, -1]]", ".inf"));
  EXPECT_NE(dx.find("calib.yaml:3: dx: \".inf\" is not a finite number"), std::string::npos) << dx;
}

// A Lepton's homography beside a 640x480 CCD is read back as written, sizes and scale included;
// a file from before the thermal size was kept means the CCD's size.
TEST(CalibrationFileValidation, KeepsAHomographyAndTheThermalSize) {
  calibration::Calibration c;
  c.model.kind = calibration::AlignmentKind::homography;
  c.model.matrix << 4.01, -0.04, 2.5, 0.04, 3.99, -1.5;
  c.model.perspective << 6e-5, -5e-5;
  c.width = 640;
  c.height = 480;
  c.thermal_width = 160;
  c.thermal_height = 120;
  c.created_s = 1'800'000'000;
  const fs::path file = test::scratch_folder() / "homography.yaml";
  calibration::save_calibration(file, c);
  const calibration::Calibration back = calibration::load_calibration(file);
  EXPECT_EQ(back.model.kind, calibration::AlignmentKind::homography);
  EXPECT_LT((back.model.homography() - c.model.homography()).norm(), 1e-5);
  EXPECT_EQ(back.thermal_width, 160);
  EXPECT_EQ(back.thermal_height, 120);
  const std::string json = calibration::calibration_json(back);
  EXPECT_NE(json.find("\"thermal_size\":[160,120]"), std::string::npos) << json;
  EXPECT_NE(json.find("\"scale\":4"), std::string::npos) << json;
  EXPECT_NE(json.find("[6e-05,-5e-05,1]]"), std::string::npos) << json;

  const calibration::Calibration before = calibration::load_calibration(
      write_text("calib.yaml", calibration_text("similarity", "[[1, 0, 2], [0, 1, -1]]")));
  EXPECT_EQ(before.thermal_width, 640);
  EXPECT_EQ(before.thermal_height, 480);
  const std::string flat =
      calibration_error(calibration_text("homography", "[[1, 0, 2], [0, 1, -1]]"));
  EXPECT_NE(
      flat.find("calib.yaml:2: matrix: a homography expects [[a, b, tx], [c, d, ty], [g, h, 1]]"),
      std::string::npos)
      << flat;
  const std::string scale =
      calibration_error(calibration_text("similarity", "[[1, 0, 2], [0, 1, -1]]") + "scale: 2\n");
  EXPECT_NE(scale.find("scale: disagrees with the matrix (1)"), std::string::npos) << scale;
}

TEST(DatasetValidation, AnEmptyGroundTruthIsAnErrorNotADroppedSequence) {
  const fs::path root = test::scratch_folder() / "empty";
  write_text("empty/a/visible.txt", "1,1,10,10\n");
  write_text("empty/b/visible.txt", "");
  try {
    eval::load_dataset(root);
    FAIL() << "took an empty ground truth";
  } catch (const base::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("b/visible.txt: no boxes: an empty ground truth"),
              std::string::npos)
        << e.what();
  }
}

TEST(DatasetValidation, RefusesModalitiesThatDifferByMoreThanOneRow) {
  std::string visible;
  std::string infrared;
  for (int i = 0; i < 115; ++i) visible += "1,1,10,10\n";
  for (int i = 0; i < 50; ++i) infrared += "1,1,10,10\n";
  write_text("short/a/visible.txt", visible);
  write_text("short/a/infrared.txt", infrared);
  try {
    eval::load_dataset(test::scratch_folder() / "short");
    FAIL() << "took 50 infrared rows against 115 visible rows";
  } catch (const base::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("a/infrared.txt: has 50 rows but "), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("visible.txt has 115"), std::string::npos) << e.what();
  }
  // RGBT234's kite2: one infrared row short, scored on the visible box alone.
  std::string one_short;
  for (int i = 0; i < 114; ++i) one_short += "1,1,10,10\n";
  write_text("short/a/infrared.txt", one_short);
  EXPECT_EQ(eval::load_dataset(test::scratch_folder() / "short").sequences.at(0).frames(), 115u);
}

TEST(DatasetValidation, ARepeatedSequenceNameIsRefusedNamingTheListAndLine) {
  write_text("twice/a/visible.txt", "1,1,10,10\n");
  write_text("twice/b/visible.txt", "1,1,10,10\n");
  write_text("twice/SequencesName.txt",
             "\xEF\xBB\xBF"
             "a\nb\n\na\n");
  try {
    eval::load_dataset(test::scratch_folder() / "twice");
    FAIL() << "took a sequence twice";
  } catch (const base::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "SequencesName.txt:4: sequence a listed twice (first on line 1)"),
              std::string::npos)
        << e.what();
  }
}

TEST(DatasetValidation, TwoFilesThatCouldBeOneSequencesResultAreRefused) {
  const fs::path results = test::scratch_folder() / "results";
  write_text("results/BlackCar.txt", "1,1,10,10\n");
  write_text("results/CAT_BlackCar.txt", "1,1,10,10\n");
  try {
    eval::find_result_file(results, "BlackCar");
    FAIL() << "picked one of two";
  } catch (const base::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("both BlackCar.txt and CAT_BlackCar.txt could be the "
                                         "result for BlackCar"),
              std::string::npos)
        << e.what();
  }
  fs::remove(results / "BlackCar.txt");
  write_text("results/MAN_BlackCar.txt", "1,1,10,10\n");
  EXPECT_THROW(eval::find_result_file(results, "BlackCar"), base::InputError);
  fs::remove(results / "MAN_BlackCar.txt");
  write_text("results/CAT_X_BlackCar.txt", "1,1,10,10\n");
  EXPECT_EQ(eval::find_result_file(results, "BlackCar"), results / "CAT_BlackCar.txt");
}

TEST(DatasetValidation, LasherGroundTruthKeepsItsNegativeAbsentMarks) {
  write_text("lasher/seq.txt", "1,1,10,10\n-1,-1,-1,-1\n");
  write_text("lasher/test_sequences.txt", "seq\n");
  eval::DatasetOptions options;
  options.protocol = eval::Protocol::lasher;
  const eval::Dataset d = eval::load_dataset(test::scratch_folder() / "lasher", options);
  ASSERT_EQ(d.sequences.at(0).visible.size(), 2u);
  EXPECT_FALSE(is_valid(d.sequences[0].visible[1]));
}

}  // namespace
}  // namespace rgbt
