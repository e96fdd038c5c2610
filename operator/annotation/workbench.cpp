// The workbench's calls: the source's pictures and timeline, cuts, the two stages' edits, fills,
// attributes, undo, save and export, each refused by field when its input is wrong.
#include "operator/annotation/workbench.h"

#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "base/folder_name.h"
#include "base/input_error.h"
#include "base/json.h"
#include "eval/dataset.h"
#include "operator/annotation/attribute_suggestions.h"
#include "operator/http/band_pictures.h"

// Last: it brings <resolv.h>, whose `_res` macro would rewrite Eigen's parameters of that name.
#include <httplib.h>

namespace rgbt::op {

namespace fs = std::filesystem;
namespace {

// The calls are a person's clicks; the fill's tracker run is the longest and holds one thread.
constexpr std::size_t http_threads = 4;
// The contact sheet's frames: twelve at half size fit a screen beside the page.
constexpr int sheet_columns = 4;
constexpr int sheet_rows = 3;

std::string frames_text(std::size_t first, std::size_t last) {
  return std::to_string(first) + ".." + std::to_string(last);
}

int frame_width(const FrameSet& pair) {
  return pair.visible.empty() ? pair.infrared.cols : pair.visible.cols;
}
int frame_height(const FrameSet& pair) {
  return pair.visible.empty() ? pair.infrared.rows : pair.visible.rows;
}

// A picture's query (?band=visible&frame=12) as the JSON the calls' checks read: a number where
// the text is one, so that "frame=x" is refused as the text it was.
nlohmann::json query_of(const httplib::Request& req) {
  nlohmann::json query = nlohmann::json::object();
  for (const auto& [key, text] : req.params) {
    char* end = nullptr;
    const long long number = std::strtoll(text.c_str(), &end, 10);
    query[key] = !text.empty() && *end == '\0' ? nlohmann::json(number) : nlohmann::json(text);
  }
  return query;
}

// body.attribute as text, else a 400 naming it; the model refuses a text that is none of the
// twelve.
std::string attribute_of(const nlohmann::json& body) {
  if (!body.contains("attribute") || !body["attribute"].is_string())
    throw Refusal{400, "attribute: missing or not text (NO PO HO LI LR TC DEF FM SV MB CM BC)"};
  return body["attribute"].get<std::string>();
}

}  // namespace

Workbench::Workbench(const fs::path& source, const WorkbenchSettings& settings)
    : source_(read_annotation_source(source)),
      files_(eval::find_sequence_files(source)),
      settings_(settings),
      server_(settings.http, "annotate", workbench_assets(), http_threads) {
  const FrameSet first = eval::decode_frame(files_, 0);
  width_ = frame_width(first);
  height_ = frame_height(first);
  fs::create_directories(settings_.save_folder);
  for (const fs::directory_entry& entry : fs::directory_iterator(settings_.save_folder)) {
    const fs::path& file = entry.path();
    if (file.extension() != ".json" || file.filename().string().front() == '.') continue;
    const nlohmann::json saved = base::read_json(file);
    try {
      add_cut(saved.value("first_frame", std::size_t{0}), saved.value("last_frame", std::size_t{0}),
              saved.value("reliable", "visible") == std::string("infrared") ? Band::infrared
                                                                            : Band::visible);
    } catch (const std::exception& misfit) {  // a save of another source, or of a longer one
      throw base::InputError(file, 0, std::string("first_frame, last_frame: ") + misfit.what());
    }
    cuts_.back().annotation.load(file);
  }
  picture_routes();
  cut_routes();
  stage_routes();
  output_routes();
  server_.listen();
}

Workbench::~Workbench() { server_.stop(); }

void Workbench::add_cut(std::size_t first, std::size_t last, Band reliable) {
  AnnotatedSequence made = named_cut(source_, first, last);
  SequenceAnnotation annotation(made, width_, height_, reliable);
  cuts_.push_back({std::move(made), std::move(annotation), {}});
}

void Workbench::save(const Cut& cut) const {
  cut.annotation.save(settings_.save_folder / (cut.made.name + ".json"));
}

Band Workbench::suggested_band(std::size_t first, std::size_t last) const {
  // No record weighs neither band: the CCD.
  return suggest_reliable_band(frames_of(source_.modality_weights, first, last));
}

std::vector<double> Workbench::luma_of(const Cut& cut, const std::vector<Box>& boxes) const {
  if (files_.visible.empty()) return {};
  cut.luma.resize(boxes.size(), {absent_target(), 0.0});
  std::vector<double> luma;
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    auto& [measured_in, value] = cut.luma[k];
    // A box without a size (NaN) never equals its last one, and reads no picture.
    if (!(measured_in == boxes[k]))
      value = picture_box_luma(files_.visible[cut.made.first - 1 + k], boxes[k]);
    measured_in = boxes[k];
    luma.push_back(value);
  }
  return luma;
}

AnnotatedSequence Workbench::for_export(const Cut& cut) const {
  AnnotatedSequence s = cut.annotation.as_sequence();
  s.suggested =
      suggest_attributes(s.visible, frames_of(source_.table_deg, cut.made.first, cut.made.last),
                         luma_of(cut, s.visible));
  return s;
}

nlohmann::json Workbench::cut_json(const Cut& cut) const {
  nlohmann::json state = cut.annotation.to_json();
  state["name"] = cut.made.name;
  // The suggestions and the review are numbered as the timeline is: the source's frames.
  const AnnotatedSequence exported = for_export(cut);
  nlohmann::json suggested = nlohmann::json::object();
  for (const auto& [attribute, frame] : exported.suggested)
    suggested[attribute] = cut.made.first + frame - 1;
  state["suggested"] = suggested;
  // The attributes some frame shows: the export gives them to the sequence whatever its ticks.
  nlohmann::json on_frames = nlohmann::json::array();
  for (const auto& [attribute, flags] : exported.frame_attributes) on_frames.push_back(attribute);
  state["frame_attributes"] = on_frames;
  std::vector<FrameAnnotation> frames;
  for (std::size_t k = 1; k <= cut.annotation.frames(); ++k)
    frames.push_back(cut.annotation.frame(k));
  nlohmann::json review = nlohmann::json::array();
  for (const std::size_t k :
       review_frames(frames, frames_of(source_.confidence, cut.made.first, cut.made.last)))
    review.push_back(cut.made.first + k - 1);
  state["review"] = review;
  return state;
}

nlohmann::json Workbench::cuts_json() const {
  nlohmann::json cuts = nlohmann::json::array();
  for (const Cut& cut : cuts_) cuts.push_back(cut_json(cut));
  return cuts;
}

nlohmann::json Workbench::source_json() const {
  nlohmann::json boxes = nlohmann::json::array();
  for (const Box& b : source_.visible) boxes.push_back({b.x, b.y, b.w, b.h});
  return {{"folder", fs::absolute(source_.folder).string()},
          {"name", source_.folder.filename().string()},
          {"session", source_.session},
          {"frames", source_.frames()},
          {"width", width_},
          {"height", height_},
          {"table_deg", source_.table_deg},
          {"confidence", source_.confidence},
          {"modality_weights", source_.modality_weights},
          {"boxes", boxes},
          {"attributes", sequence_attributes},
          {"cuts", cuts_json()}};
}

Workbench::Cut& Workbench::cut_of(const nlohmann::json& body) {
  if (!body.contains("sequence") || !body["sequence"].is_string())
    throw Refusal{400, "sequence: missing or not text (the name of a cut)"};
  const std::string name = body["sequence"].get<std::string>();
  for (Cut& cut : cuts_)
    if (cut.made.name == name) return cut;
  throw Refusal{400, "sequence: \"" + name + "\" is none of the cuts"};
}

std::size_t Workbench::frame_in(const Cut& cut, const nlohmann::json& body, const char* key) const {
  const std::size_t frame = frame_number_of(body, key);
  if (frame < cut.made.first || frame > cut.made.last)
    throw Refusal{400, std::string(key) + ": " + std::to_string(frame) + " is outside " +
                           cut.made.name + "'s frames " +
                           frames_text(cut.made.first, cut.made.last)};
  return frame - cut.made.first + 1;
}

nlohmann::json Workbench::edit(const nlohmann::json& body,
                               const std::function<void(Cut&)>& change) {
  const std::lock_guard<std::mutex> lock(mutex_);
  Cut& cut = cut_of(body);
  change(cut);
  save(cut);  // after every change: a killed workbench loses nothing but the change in flight
  return cut_json(cut);
}

void Workbench::picture_get(const char* path,
                            const std::function<cv::Mat(const nlohmann::json&)>& draw) {
  server_.http().Get(path, [this, path, draw](const httplib::Request& req, httplib::Response& res) {
    if (!server_.may_read(req, res)) return;
    try {
      std::vector<unsigned char> jpeg;
      cv::imencode(".jpg", draw(query_of(req)), jpeg, {cv::IMWRITE_JPEG_QUALITY, 90});
      res.set_header("Cache-Control", "no-store");
      res.set_content(reinterpret_cast<const char*>(jpeg.data()), jpeg.size(), "image/jpeg");
    } catch (const Refusal& refusal) {
      answer(res, refusal.status, {{"error", std::string(path) + ": " + refusal.why}});
    }
  });
}

void Workbench::picture_routes() {
  picture_get("/picture", [this](const nlohmann::json& query) {
    const std::string band = choice_of(query, "band", {"visible", "infrared", "blend"});
    const std::size_t frame = frame_number_of(query, "frame");
    if (frame > source_.frames())
      throw Refusal{400, "frame: " + std::to_string(frame) + " is outside the source's frames " +
                             frames_text(1, source_.frames())};
    const FrameSet pair = eval::decode_frame(files_, frame - 1);
    return band == "visible"    ? pair.visible
           : band == "infrared" ? pair.infrared
                                : heat_blend(pair.visible, pair.infrared);
  });
  picture_get("/contact-sheet", [this](const nlohmann::json& query) {
    const std::lock_guard<std::mutex> lock(mutex_);
    return contact_sheet(cut_of(query));
  });
}

// Frames sampled evenly over the cut, first and last among them, at half size: the CCD with both
// bands' boxes (stage one green, the other band yellow) and the frame's number.
cv::Mat Workbench::contact_sheet(const Cut& cut) const {
  const int w = width_ / 2;
  const int h = height_ / 2;
  cv::Mat sheet(h * sheet_rows, w * sheet_columns, CV_8UC3, cv::Scalar::all(0));
  const std::size_t frames = cut.annotation.frames();
  const std::size_t cells = std::min<std::size_t>(sheet_rows * sheet_columns, frames);
  for (std::size_t c = 0; c < cells; ++c) {
    const std::size_t k = cells == 1 ? 1 : 1 + c * (frames - 1) / (cells - 1);
    const FrameAnnotation& f = cut.annotation.frame(k);
    cv::Mat cell;
    cv::resize(eval::decode_frame(files_, cut.made.first + k - 2).visible, cell, {w, h}, 0, 0,
               cv::INTER_AREA);
    const Band other = cut.annotation.reliable() == Band::visible ? Band::infrared : Band::visible;
    for (const auto& [band, colour] :
         {std::pair{cut.annotation.reliable(), cv::Scalar(80, 220, 60)},
          std::pair{other, cv::Scalar(0, 220, 255)}}) {
      const Box& b = band == Band::visible ? f.visible : f.infrared;
      if (f.absent || !is_valid(b)) continue;
      cv::rectangle(cell,
                    cv::Rect(static_cast<int>((b.x - 1) / 2), static_cast<int>((b.y - 1) / 2),
                             static_cast<int>(b.w / 2), static_cast<int>(b.h / 2)),
                    colour, 1);
    }
    const std::string label = std::to_string(cut.made.first + k - 1) + (f.absent     ? " absent"
                                                                        : f.adjusted ? " adj"
                                                                                     : "");
    cv::putText(cell, label, {4, 14}, cv::FONT_HERSHEY_SIMPLEX, 0.4, {255, 255, 255}, 1,
                cv::LINE_AA);
    const int column = static_cast<int>(c) % sheet_columns;
    const int row = static_cast<int>(c) / sheet_columns;
    cell.copyTo(sheet(cv::Rect(column * w, row * h, w, h)));
  }
  return sheet;
}

void Workbench::cut_routes() {
  server_.read("/api/source", [this](const httplib::Request&) {
    const std::lock_guard<std::mutex> lock(mutex_);
    return source_json();
  });
  server_.post("/api/cut", [this](const nlohmann::json& body) {
    const std::size_t first = frame_number_of(body, "first");
    const std::size_t last = frame_number_of(body, "last");
    const std::string range = " (the source has frames " + frames_text(1, source_.frames()) + ")";
    if (first > source_.frames())
      throw Refusal{400, "first: frame " + std::to_string(first) + " is outside" + range};
    if (last < first)
      throw Refusal{400, "last: frame " + std::to_string(last) + " is before the first, " +
                             std::to_string(first)};
    if (last > source_.frames())
      throw Refusal{400, "last: frame " + std::to_string(last) + " is outside" + range};
    const Band reliable = !body.contains("reliable") ? suggested_band(first, last)
                          : choice_of(body, "reliable", {"visible", "infrared"}) == "infrared"
                              ? Band::infrared
                              : Band::visible;
    const std::lock_guard<std::mutex> lock(mutex_);
    const std::string name = named_cut(source_, first, last).name;
    for (const Cut& cut : cuts_)
      if (cut.made.name == name) throw Refusal{409, "first: the cut " + name + " exists already"};
    add_cut(first, last, reliable);
    save(cuts_.back());
    return cut_json(cuts_.back());
  });
  server_.post("/api/cut/remove", [this](const nlohmann::json& body) {
    const std::lock_guard<std::mutex> lock(mutex_);
    Cut& cut = cut_of(body);
    const std::string name = cut.made.name;
    fs::remove(settings_.save_folder / (name + ".json"));
    cuts_.erase(cuts_.begin() + (&cut - cuts_.data()));
    return nlohmann::json{{"removed", name}};
  });
}

void Workbench::stage_routes() {
  server_.post("/api/keyframe", [this](const nlohmann::json& body) {
    return edit(body, [&](Cut& cut) {
      cut.annotation.set_keyframe(frame_in(cut, body), box_of(body, width_, height_));
    });
  });
  server_.post("/api/keyframe/clear", [this](const nlohmann::json& body) {
    return edit(body, [&](Cut& cut) { cut.annotation.clear_keyframe(frame_in(cut, body)); });
  });
  server_.post("/api/absent", [this](const nlohmann::json& body) {
    return edit(body, [&](Cut& cut) {
      cut.annotation.mark_absent(frame_in(cut, body), flag_of(body, "absent"));
    });
  });
  server_.post("/api/fill", [this](const nlohmann::json& body) {
    const std::string method = choice_of(body, "method", {"sgt", "interpolation"});
    return edit(body, [&](Cut& cut) {
      const std::size_t first = cut.made.first;
      const FrameSource frames = [this, first](std::size_t k) {
        return eval::decode_frame(files_, first - 1 + k);
      };
      cut.annotation.fill(method == "sgt" ? &frames : nullptr);
    });
  });
  server_.post("/api/adjust", [this](const nlohmann::json& body) {
    return edit(body, [&](Cut& cut) {
      cut.annotation.adjust(frame_in(cut, body), box_of(body, width_, height_));
    });
  });
  server_.post("/api/attribute", [this](const nlohmann::json& body) {
    const std::string attribute = attribute_of(body);
    const bool on = flag_of(body, "on");
    return edit(body, [&](Cut& cut) { cut.annotation.tick(attribute, on); });
  });
  server_.post("/api/frame-attribute", [this](const nlohmann::json& body) {
    const std::string attribute = attribute_of(body);
    const bool on = flag_of(body, "on");
    return edit(body, [&](Cut& cut) { cut.annotation.flag(frame_in(cut, body), attribute, on); });
  });
  server_.post("/api/undo", [this](const nlohmann::json& body) {
    return edit(body, [](Cut& cut) {
      if (!cut.annotation.undo()) throw Refusal{409, "sequence: nothing to undo"};
    });
  });
}

void Workbench::output_routes() {
  server_.post("/api/save", [this](const nlohmann::json&) {
    const std::lock_guard<std::mutex> lock(mutex_);
    nlohmann::json saved = nlohmann::json::array();
    for (const Cut& cut : cuts_) {
      save(cut);
      saved.push_back((settings_.save_folder / (cut.made.name + ".json")).string());
    }
    return nlohmann::json{{"saved", saved}};
  });
  server_.post("/api/export", [this](const nlohmann::json& body) {
    if (!body.contains("name") || !body["name"].is_string())
      throw Refusal{400, "name: missing or not text (the dataset's folder under the export root)"};
    const std::string name = body["name"].get<std::string>();
    base::check_folder_name(name, "dataset");
    const std::string layout = choice_of(body, "layout", {"rgbt234", "gtot", "lasher"});
    const fs::path out = settings_.export_root / name;
    if (fs::exists(out))
      throw Refusal{409, "name: " + out.string() + " exists; an export writes a new folder"};
    const std::lock_guard<std::mutex> lock(mutex_);
    // A source with no cuts is one sequence, its boxes as they stand.
    std::vector<AnnotatedSequence> sequences;
    for (const Cut& cut : cuts_) sequences.push_back(for_export(cut));
    if (sequences.empty())
      sequences.push_back(cut_sequence(source_, 1, source_.frames(), /*measure_light=*/true));
    export_dataset(out, eval::protocol_from_string(layout), source_, sequences,
                   export_record_now());
    return nlohmann::json{{"folder", fs::absolute(out).string()},
                          {"layout", layout},
                          {"sequences", sequences.size()}};
  });
}

}  // namespace rgbt::op
