// The annotation workbench through real HTTP on a loopback port: the token on every change, each
// call's refusals naming the field (and changing nothing), cuts, keyframes, fills, stage two,
// absent marks, attributes, undo, the save after every change, the pictures, and the export.
#include "operator/annotation/workbench.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "base/atomic_file.h"
#include "base/json.h"
#include "eval/box_file.h"
#include "eval/synthetic_sequence.h"
#include "rig/session_folder.h"
#include "tests/unit/test_data.h"

// Last: it brings <resolv.h>, whose `_res` macro would rewrite Eigen's parameters of that name.
#include <httplib.h>

namespace rgbt::app {

// The tests reach the rooms the application assembles.
using namespace rig;
using namespace op;
namespace {
namespace fs = std::filesystem;

const std::string token = "workbench-token-0123456789";

// A generated 40-frame sequence, 320x240, as the workbench's source.
fs::path source_sequence() {
  const fs::path folder = test::scratch_folder() / "workbench-source";
  if (!fs::exists(folder)) eval::write_synthetic_sequence(folder, {.frames = 40});
  return folder;
}

// The generated sequence as a capture session would hold it, with the tracker's record: the CCD
// weighed more on frames 1-20 and the thermal band on 21-40, and the confidence falling from 0.9
// to -0.2 on frame 25 alone.
fs::path recorded_session() {
  const fs::path folder = test::scratch_folder() / "workbench-session";
  if (fs::exists(folder)) return folder;
  fs::copy(source_sequence(), folder, fs::copy_options::recursive);
  fs::remove(folder / "init.txt");
  std::ofstream(folder / "session.yaml") << session_yaml_header << "\nframes: 40\n";
  std::ofstream stamps_v(folder / "visible" / "timestamps.txt");
  std::ofstream stamps_i(folder / "infrared" / "timestamps.txt");
  std::ofstream table(folder / "turntable.txt");
  std::ofstream tracker(folder / "tracker.txt");
  for (int k = 1; k <= 40; ++k) {
    stamps_v << k * 33'333'333 << "\n";
    stamps_i << k * 33'333'333 << "\n";
    table << "0.0000\n";
    tracker << (k == 25 ? "-0.2000" : "0.9000") << (k <= 20 ? ",0.8000,0.3000" : ",0.2000,0.7000")
            << "\n";
  }
  return folder;
}

struct WorkbenchBench {
  explicit WorkbenchBench(const std::string& sitting = "sitting",
                          const fs::path& source = source_sequence())
      : root(test::scratch_folder() / sitting),
        workbench(source, settings(root)),
        client("127.0.0.1", workbench.server().port()) {
    client.set_read_timeout(20, 0);  // an SGT fill of a few frames, on a loaded machine
  }
  static WorkbenchSettings settings(const fs::path& root) {
    WorkbenchSettings s;
    s.http.port = ListenSettings::any_free_port;
    s.http.token = token;
    s.save_folder = root / "saves";
    s.export_root = root;
    return s;
  }
  // A call's status and JSON answer.
  std::pair<int, nlohmann::json> post(const std::string& path, const nlohmann::json& body,
                                      const std::string& with = token) {
    const httplib::Result r =
        client.Post(path, {{"Authorization", "Bearer " + with}}, body.dump(), "application/json");
    if (!r) return {-1, {}};
    return {r->status, nlohmann::json::parse(r->body)};
  }
  // The refusal's error text, expecting `status`.
  std::string refused(const std::string& path, const nlohmann::json& body, int status = 400) {
    const auto [code, answer] = post(path, body);
    EXPECT_EQ(code, status) << path << " " << body.dump() << " " << answer.dump();
    return answer.value("error", "");
  }
  nlohmann::json source() {
    const httplib::Result r = client.Get("/api/source", {{"Authorization", "Bearer " + token}});
    EXPECT_TRUE(r && r->status == 200);
    return r ? nlohmann::json::parse(r->body) : nlohmann::json::object();
  }
  nlohmann::json cut(const nlohmann::json& body) {
    const auto [code, state] = post("/api/cut", body);
    EXPECT_EQ(code, 200) << state.dump();
    return state;
  }
  std::string saved(const std::string& name) const {
    return base::read_json(root / "saves" / (name + ".json")).dump();
  }

  fs::path root;
  Workbench workbench;
  httplib::Client client;
};

std::string text_of(const fs::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

nlohmann::json frame_of(const nlohmann::json& state, std::size_t source_frame) {
  return state["frames"][source_frame - state["first_frame"].get<std::size_t>()];
}

TEST(Workbench, WithoutTheTokenNothingIsReadOrChanged) {
  WorkbenchBench b("no-token");
  b.cut({{"first", 1}, {"last", 10}});
  const std::string before = b.saved("workbench-source-1-10");
  EXPECT_EQ(b.post("/api/cut", {{"first", 11}, {"last", 20}}, "wrong-token").first, 401);
  EXPECT_EQ(
      b.post("/api/keyframe",
             {{"sequence", "workbench-source-1-10"}, {"frame", 2}, {"box", {5, 5, 20, 20}}}, "")
          .first,
      401);
  EXPECT_EQ(b.post("/api/export", {{"name", "d"}, {"layout", "rgbt234"}}, "x").first, 401);
  EXPECT_EQ(b.client.Get("/api/source")->status, 401);
  EXPECT_EQ(b.client.Get("/picture?band=visible&frame=1")->status, 401);
  EXPECT_EQ(b.source()["cuts"].size(), 1u);
  EXPECT_EQ(b.saved("workbench-source-1-10"), before);
  EXPECT_FALSE(fs::exists(b.root / "d"));
}

TEST(Workbench, ACutIsRefusedByField) {
  WorkbenchBench b("cut-refusals");
  EXPECT_EQ(b.refused("/api/cut", {{"first", 30}, {"last", 10}}),
            "/api/cut: last: frame 10 is before the first, 30");
  EXPECT_EQ(b.refused("/api/cut", {{"first", 0}, {"last", 10}}),
            "/api/cut: first: 0 is not a frame number (from 1)");
  EXPECT_EQ(b.refused("/api/cut", {{"first", "a"}, {"last", 10}}),
            "/api/cut: first: \"a\" is not a frame number (from 1)");
  EXPECT_EQ(b.refused("/api/cut", {{"first", 5}}), "/api/cut: last: missing (a frame, from 1)");
  EXPECT_EQ(b.refused("/api/cut", {{"first", 5}, {"last", 41}}),
            "/api/cut: last: frame 41 is outside (the source has frames 1..40)");
  EXPECT_EQ(b.refused("/api/cut", {{"first", 1}, {"last", 4}, {"reliable", "uv"}}),
            "/api/cut: reliable: \"uv\" is not visible or infrared");
  EXPECT_TRUE(b.source()["cuts"].empty());
  const nlohmann::json cut = b.cut({{"first", 5}, {"last", 14}, {"reliable", "infrared"}});
  EXPECT_EQ(cut["name"], "workbench-source-5-14");
  EXPECT_EQ(cut["reliable"], "infrared");
  EXPECT_EQ(cut["frames"].size(), 10u);
  EXPECT_EQ(b.refused("/api/cut", {{"first", 5}, {"last", 14}}, 409),
            "/api/cut: first: the cut workbench-source-5-14 exists already");
  EXPECT_EQ(b.post("/api/cut/remove", {{"sequence", "workbench-source-5-14"}}).first, 200);
  EXPECT_TRUE(b.source()["cuts"].empty());
  EXPECT_FALSE(fs::exists(b.root / "saves" / "workbench-source-5-14.json"));
}

TEST(Workbench, ASessionsTrackerRecordSuggestsTheBandAndMarksConfidenceJumps) {
  WorkbenchBench b("tracker-record", recorded_session());
  const nlohmann::json source = b.source();
  ASSERT_EQ(source["confidence"].size(), 40u);
  EXPECT_EQ(source["confidence"][24], -0.2);
  EXPECT_EQ(source["modality_weights"][0], nlohmann::json({0.8, 0.3}));
  // The CCD is also what a source without a record gets: the thermal cut below is what shows
  // the suggestion following the weights.
  EXPECT_EQ(b.cut({{"first", 1}, {"last", 20}})["reliable"], "visible");
  const nlohmann::json thermal = b.cut({{"first", 21}, {"last", 40}});
  EXPECT_EQ(thermal["reliable"], "infrared");
  // The boxes are the generated truth, which moves smoothly: only the confidence's fall and
  // rise are to review.
  EXPECT_EQ(thermal["review"], nlohmann::json({25, 26}));
  EXPECT_EQ(b.cut({{"first", 22}, {"last", 40}, {"reliable", "visible"}})["reliable"], "visible");
  // A sequence folder has no record: the CCD, and the boxes alone decide the review.
  WorkbenchBench plain("no-tracker-record");
  EXPECT_TRUE(plain.source()["confidence"].empty());
  EXPECT_EQ(plain.cut({{"first", 21}, {"last", 40}})["reliable"], "visible");
}

TEST(Workbench, AnEditIsRefusedByFieldAndChangesNothing) {
  WorkbenchBench b("edit-refusals");
  const std::string seq = "workbench-source-11-30";
  b.cut({{"first", 11}, {"last", 30}});
  ASSERT_EQ(
      b.post("/api/keyframe", {{"sequence", seq}, {"frame", 11}, {"box", {20, 20, 30, 40}}}).first,
      200);
  const std::string before = b.saved(seq);
  EXPECT_EQ(
      b.refused("/api/keyframe", {{"sequence", seq}, {"frame", 12}, {"box", {300, 10, 30, 40}}}),
      "/api/keyframe: box: [300,10,30,40] does not lie inside the 320x240 frame (1-based x, y)");
  EXPECT_EQ(b.refused("/api/keyframe", {{"sequence", seq}, {"frame", 12}, {"box", {1, 2, 3}}}),
            "/api/keyframe: box: [1,2,3] is not [x, y, w, h], four numbers");
  EXPECT_EQ(b.refused("/api/adjust", {{"sequence", seq}, {"frame", 12}, {"box", {5, 5, 0, 10}}}),
            "/api/adjust: box: [5,5,0,10] has no size (w and h must be positive)");
  EXPECT_EQ(b.refused("/api/keyframe", {{"sequence", seq}, {"frame", 31}, {"box", {5, 5, 9, 9}}}),
            "/api/keyframe: frame: 31 is outside workbench-source-11-30's frames 11..30");
  EXPECT_EQ(
      b.refused("/api/keyframe", {{"sequence", "s-1-2"}, {"frame", 12}, {"box", {5, 5, 9, 9}}}),
      "/api/keyframe: sequence: \"s-1-2\" is none of the cuts");
  EXPECT_EQ(b.refused("/api/absent", {{"sequence", seq}, {"frame", 12}, {"absent", "yes"}}),
            "/api/absent: absent: \"yes\" is not true or false");
  EXPECT_EQ(b.refused("/api/fill", {{"sequence", seq}, {"method", "sgt"}}),
            "/api/fill: keyframes: 1 set; a fill needs two or more");
  EXPECT_EQ(b.refused("/api/fill", {{"sequence", seq}, {"method", "guess"}}),
            "/api/fill: method: \"guess\" is not sgt or interpolation");
  EXPECT_EQ(b.refused("/api/attribute", {{"sequence", seq}, {"attribute", "SC"}, {"on", true}}),
            "/api/attribute: attribute \"SC\" is none of the paper's: NO PO HO LI LR TC DEF FM SV "
            "MB CM BC");
  EXPECT_EQ(b.refused("/api/keyframe", nlohmann::json::array()),
            "/api/keyframe: the body: expected a JSON object");
  EXPECT_EQ(b.saved(seq), before);
}

TEST(Workbench, TheTwoStagesFillsAttributesAndUndoAreSavedAfterEveryChange) {
  WorkbenchBench b("stages");
  const std::string seq = "workbench-source-11-30";
  b.cut({{"first", 11}, {"last", 30}});
  const auto edit = [&](const std::string& path, nlohmann::json body) {
    body["sequence"] = seq;
    const auto [code, state] = b.post(path, body);
    EXPECT_EQ(code, 200) << path << " " << state.dump();
    EXPECT_EQ(base::read_json(b.root / "saves" / (seq + ".json")).dump(),
              [&] {
                nlohmann::json saved = state;
                for (const char* shown : {"name", "suggested", "review", "frame_attributes"})
                  saved.erase(shown);
                return saved.dump();
              }())
        << path << ": the save is not the state answered";
    return state;
  };
  edit("/api/keyframe", {{"frame", 11}, {"box", {20, 30, 40, 50}}});
  nlohmann::json state = edit("/api/keyframe", {{"frame", 30}, {"box", {77, 49, 40, 50}}});
  EXPECT_TRUE(frame_of(state, 30)["keyframe"]);
  state = edit("/api/fill", {{"method", "interpolation"}});
  // 57 px right and 19 down over 19 frames: 3 and 1 a frame.
  EXPECT_EQ(frame_of(state, 20)["visible"], nlohmann::json({47, 39, 40, 50}));
  EXPECT_EQ(frame_of(state, 20)["infrared"], nlohmann::json({47, 39, 40, 50}));
  state = edit("/api/adjust", {{"frame", 20}, {"box", {50, 40, 40, 50}}});
  EXPECT_TRUE(frame_of(state, 20)["adjusted"]);
  EXPECT_EQ(frame_of(state, 20)["infrared"], nlohmann::json({50, 40, 40, 50}));
  EXPECT_EQ(frame_of(state, 20)["visible"], nlohmann::json({47, 39, 40, 50}));
  state = edit("/api/fill", {{"method", "sgt"}});
  EXPECT_EQ(frame_of(state, 20)["infrared"], nlohmann::json({50, 40, 40, 50}))
      << "a fill kept stage two's adjustment";
  EXPECT_EQ(frame_of(state, 30)["visible"], nlohmann::json({77, 49, 40, 50}));
  state = edit("/api/absent", {{"frame", 25}, {"absent", true}});
  EXPECT_TRUE(frame_of(state, 25)["absent"]);
  state = edit("/api/attribute", {{"attribute", "CM"}, {"on", true}});
  EXPECT_EQ(state["attributes"], nlohmann::json({"CM"}));
  state = edit("/api/undo", nlohmann::json::object());
  EXPECT_TRUE(state["attributes"].empty());
  state = edit("/api/keyframe/clear", {{"frame", 30}});
  EXPECT_FALSE(frame_of(state, 30)["keyframe"]);
  // The suggestions and the review are numbered as the source is: FM where the fill's box moved
  // from the absent frame's neighbour is judged, the review where the bands part.
  EXPECT_TRUE(state["review"].is_array());
  EXPECT_TRUE(state["suggested"].is_object());
}

TEST(Workbench, ASecondSittingTakesUpTheFirstOnesSaves) {
  {
    WorkbenchBench b("two-sittings");
    b.cut({{"first", 3}, {"last", 8}});
    b.post("/api/keyframe",
           {{"sequence", "workbench-source-3-8"}, {"frame", 4}, {"box", {10, 10, 20, 20}}});
  }
  WorkbenchBench again("two-sittings");
  const nlohmann::json cuts = again.source()["cuts"];
  ASSERT_EQ(cuts.size(), 1u);
  EXPECT_EQ(frame_of(cuts[0], 4)["visible"], nlohmann::json({10, 10, 20, 20}));
  EXPECT_TRUE(frame_of(cuts[0], 4)["keyframe"]);
}

TEST(Workbench, RefusesASaveThatDoesNotFitItsSourceNamingTheFile) {
  const fs::path root = test::scratch_folder() / "misfit";
  fs::create_directories(root / "saves");
  const fs::path save = root / "saves" / "other-30-50.json";
  base::write_file_atomically(save,
                              R"({"format": "rgbt-rig sequence annotation 1", "first_frame": 30,)"
                              R"( "last_frame": 50, "frames": []})");
  try {
    const Workbench workbench(source_sequence(), WorkbenchBench::settings(root));
    ADD_FAILURE() << "a save of frames 30..50 was taken for a source of 40";
  } catch (const std::runtime_error& refused) {
    EXPECT_EQ(
        std::string(refused.what())
            .rfind(save.string() + ": first_frame, last_frame: cut last frame 50 is outside", 0),
        0u)
        << refused.what();
  }
}

TEST(Workbench, ServesBothBandsTheBlendAndAContactSheet) {
  WorkbenchBench b("pictures");
  for (const char* band : {"visible", "infrared", "blend"}) {
    SCOPED_TRACE(band);
    const httplib::Result r =
        b.client.Get(std::string("/picture?band=") + band + "&frame=40&token=" + token);
    ASSERT_TRUE(r && r->status == 200);
    EXPECT_EQ(r->get_header_value("Content-Type"), "image/jpeg");
    const cv::Mat picture = cv::imdecode(std::vector<unsigned char>(r->body.begin(), r->body.end()),
                                         cv::IMREAD_UNCHANGED);
    EXPECT_EQ(picture.cols, 320);
    EXPECT_EQ(picture.rows, 240);
    EXPECT_EQ(picture.channels(), std::string(band) == "infrared" ? 1 : 3);
  }
  const auto refusal = [&](const std::string& query) {
    const httplib::Result r = b.client.Get("/picture?" + query + "&token=" + token);
    EXPECT_EQ(r ? r->status : -1, 400) << query;
    return r ? nlohmann::json::parse(r->body).value("error", "") : "";
  };
  EXPECT_EQ(refusal("band=uv&frame=1"),
            "/picture: band: \"uv\" is not visible or infrared or blend");
  EXPECT_EQ(refusal("band=visible&frame=41"),
            "/picture: frame: 41 is outside the source's frames 1..40");
  b.cut({{"first", 3}, {"last", 30}});
  const httplib::Result sheet =
      b.client.Get("/contact-sheet?sequence=workbench-source-3-30&token=" + token);
  ASSERT_TRUE(sheet && sheet->status == 200);
  const cv::Mat twelve = cv::imdecode(
      std::vector<unsigned char>(sheet->body.begin(), sheet->body.end()), cv::IMREAD_COLOR);
  EXPECT_EQ(twelve.cols, 4 * 160);  // four columns and three rows of half-size frames
  EXPECT_EQ(twelve.rows, 3 * 120);
  EXPECT_EQ(b.client.Get("/contact-sheet?sequence=workbench-source-3-30")->status, 401);
  const httplib::Result unknown = b.client.Get("/contact-sheet?sequence=s-1-2&token=" + token);
  ASSERT_TRUE(unknown && unknown->status == 400);
  EXPECT_EQ(nlohmann::json::parse(unknown->body)["error"],
            "/contact-sheet: sequence: \"s-1-2\" is none of the cuts");
  EXPECT_EQ(refusal("band=visible&frame=x"),
            "/picture: frame: \"x\" is not a frame number (from 1)");
}

TEST(Workbench, SuggestsLowIlluminationWhereTheBoxOnTheCcdTurnsDarkAsTheExportDoes) {
  // The generated sequence darkens over its middle third; the first frame whose true box has a
  // mean luma under 50, read here straight from the files, is the one LI names.
  WorkbenchBench b("low-light");
  const std::vector<Box> truth = eval::read_boxes(source_sequence() / "visible.txt");
  std::size_t dark = 0;
  for (std::size_t k = 0; k < truth.size() && dark == 0; ++k) {
    char name[48];
    std::snprintf(name, sizeof name, "visible/%05zuv.png", k + 1);
    const cv::Mat grey = cv::imread((source_sequence() / name).string(), cv::IMREAD_GRAYSCALE);
    const Box& t = truth[k];
    const cv::Rect inside = cv::Rect(static_cast<int>(t.x) - 1, static_cast<int>(t.y) - 1,
                                     static_cast<int>(t.w), static_cast<int>(t.h)) &
                            cv::Rect(0, 0, grey.cols, grey.rows);
    if (cv::mean(grey(inside))[0] < 50) dark = k + 1;
  }
  ASSERT_GT(dark, 10u);
  ASSERT_LT(dark, 30u);
  const nlohmann::json cut = b.cut({{"first", 5}, {"last", 40}});
  EXPECT_EQ(cut["suggested"].value("LI", 0), dark);
  // Before the darkening, none.
  EXPECT_EQ(b.cut({{"first", 1}, {"last", 10}})["suggested"].count("LI"), 0u);
  // `annotate --export` reads the pictures for it as well, numbering the cut's frames from 1.
  const AnnotationSource source = read_annotation_source(source_sequence());
  EXPECT_EQ(cut_sequence(source, 5, 40, /*measure_light=*/true).suggested.at("LI"), dark - 4);
  EXPECT_EQ(cut_sequence(source, 5, 40).suggested.count("LI"), 0u) << "without the pictures";
  EXPECT_EQ(cut_sequence(source, 1, 10, /*measure_light=*/true).suggested.count("LI"), 0u);
}

TEST(Workbench, ExportsTheAnnotatedCutsAndRefusesBadInputByField) {
  WorkbenchBench b("export");
  const std::string seq = "workbench-source-2-6";
  b.cut({{"first", 2}, {"last", 6}});
  b.post("/api/keyframe", {{"sequence", seq}, {"frame", 2}, {"box", {10, 10, 20, 20}}});
  b.post("/api/keyframe", {{"sequence", seq}, {"frame", 6}, {"box", {18, 14, 20, 20}}});
  b.post("/api/fill", {{"sequence", seq}, {"method", "interpolation"}});
  b.post("/api/adjust", {{"sequence", seq}, {"frame", 4}, {"box", {15, 13, 21, 21}}});
  b.post("/api/attribute", {{"sequence", seq}, {"attribute", "PO"}, {"on", true}});
  // Frames 3 and 4 (the cut's second and third) show fast motion.
  for (const int frame : {3, 4}) {
    const auto [status, state] =
        b.post("/api/frame-attribute",
               {{"sequence", seq}, {"frame", frame}, {"attribute", "FM"}, {"on", true}});
    ASSERT_EQ(status, 200) << state.dump();
    EXPECT_EQ(frame_of(state, frame)["attributes"], nlohmann::json({"FM"}));
  }
  EXPECT_EQ(b.refused("/api/frame-attribute",
                      {{"sequence", seq}, {"frame", 7}, {"attribute", "FM"}, {"on", true}}),
            "/api/frame-attribute: frame: 7 is outside " + seq + "'s frames 2..6");
  EXPECT_EQ(b.refused("/api/frame-attribute",
                      {{"sequence", seq}, {"frame", 3}, {"attribute", "SC"}, {"on", true}})
                .substr(0, 59),
            "/api/frame-attribute: attribute \"SC\" is none of the paper's");
  EXPECT_EQ(b.refused("/api/frame-attribute", {{"sequence", seq}, {"frame", 3}, {"on", true}}),
            "/api/frame-attribute: attribute: missing or not text (NO PO HO LI LR TC DEF FM SV MB "
            "CM BC)");
  EXPECT_EQ(b.refused("/api/export", {{"name", "../up"}, {"layout", "rgbt234"}}),
            "/api/export: name: \"../up\" is not a dataset name (1 to 64 letters, digits, '.', "
            "'_' or '-', not starting with '.')");
  EXPECT_EQ(b.refused("/api/export", {{"name", "d"}, {"layout", "vot"}}),
            "/api/export: layout: \"vot\" is not rgbt234 or gtot or lasher");
  EXPECT_FALSE(fs::exists(b.root / "d"));
  const auto [code, answer] = b.post("/api/export", {{"name", "d"}, {"layout", "rgbt234"}});
  ASSERT_EQ(code, 200) << answer.dump();
  EXPECT_EQ(answer["sequences"], 1);
  const fs::path gt = b.root / "d" / "gt" / seq;
  const std::vector<Box> visible = eval::read_boxes(gt / "visible.txt");
  const std::vector<Box> infrared = eval::read_boxes(gt / "infrared.txt");
  ASSERT_EQ(visible.size(), 5u);
  EXPECT_EQ(visible[2], (Box{14, 12, 20, 20}));
  EXPECT_EQ(infrared[2], (Box{15, 13, 21, 21}));
  EXPECT_EQ(infrared[1], visible[1]);
  EXPECT_EQ(text_of(b.root / "d" / "attributes" / "PO.txt"), "1\n");
  EXPECT_EQ(text_of(b.root / "d" / "attributes" / "FM.txt"), "1\n") << "flagged on its frames";
  EXPECT_EQ(text_of(gt / "frame_attributes" / "FM.txt"), "0\n1\n1\n0\n0\n");
  EXPECT_FALSE(fs::exists(gt / "frame_attributes" / "PO.txt")) << "ticked for the sequence only";
  EXPECT_EQ(text_of(b.root / "d" / "attributes" / "SequencesName.txt"), seq + "\n");
  EXPECT_EQ(
      b.refused("/api/export", {{"name", "d"}, {"layout", "rgbt234"}}, 409),
      "/api/export: name: " + (b.root / "d").string() + " exists; an export writes a new folder");
}

TEST(Workbench, ServesOnlyItsCompiledInFilesAndBoundsItsInput) {
  WorkbenchBench b("files");
  const httplib::Result page = b.client.Get("/");
  ASSERT_TRUE(page && page->status == 200);
  EXPECT_NE(page->body.find("<title>rgbt-rig annotate</title>"), std::string::npos);
  EXPECT_EQ(b.client.Get("/workbench.js")->status, 200);
  EXPECT_EQ(b.client.Get("/operator.js")->status, 200);
  for (const char* path : {"/console.js", "/index.html", "/../CMakeLists.txt", "/saves"})
    EXPECT_EQ(b.client.Get(path)->status, 404) << path;
  const httplib::Result big = b.client.Post("/api/cut", {{"Authorization", "Bearer " + token}},
                                            std::string(10'000, ' '), "application/json");
  EXPECT_EQ(big ? big->status : -1, 413);
}

}  // namespace
}  // namespace rgbt::app
