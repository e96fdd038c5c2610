// The two-stage annotation of one sequence: edits, fills, undo and its save file.
#include "operator/annotation/sequence_annotation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "base/atomic_file.h"
#include "base/input_error.h"
#include "base/json.h"
#include "operator/annotation/attribute_suggestions.h"

namespace rgbt::op {

namespace {

// Each undo step copies the frames (48 bytes each): 100 steps of a 10,000-frame sequence hold
// 48 MB, what a laptop running the workbench spares without notice.
constexpr std::size_t undo_steps = 100;
constexpr double disagreeing_iou = 0.5;
constexpr double confidence_jump = 0.5;
constexpr const char* save_format = "rgbt-rig sequence annotation 1";

const char* band_name(Band band) { return band == Band::visible ? "visible" : "infrared"; }

bool jumps(const Box& before, const Box& now) {
  return is_valid(before) && is_valid(now) &&
         std::hypot(centre_x(now) - centre_x(before), centre_y(now) - centre_y(before)) >
             fast_motion_px;
}

nlohmann::json box_json(const Box& b) { return {b.x, b.y, b.w, b.h}; }

// A filled box to 1/100 px, as a capture writes its boxes: the fill's arithmetic leaves digits
// (290.299999999998) that no annotation means, and the export would write them all.
Box in_hundredths(const Box& b) {
  const auto hundredths = [](double v) { return std::round(v * 100.0) / 100.0; };
  return Box{hundredths(b.x), hundredths(b.y), hundredths(b.w), hundredths(b.h)};
}

Box box_from(const nlohmann::json& value, const std::filesystem::path& file,
             const std::string& field) {
  // A frame the source left without a box: its NaNs are written as null.
  if (value.is_array() && value.size() == 4 &&
      std::all_of(value.begin(), value.end(), [](const auto& v) { return v.is_null(); }))
    return absent_target();
  if (!value.is_array() || value.size() != 4 ||
      !std::all_of(value.begin(), value.end(), [](const auto& v) { return v.is_number(); }))
    throw base::InputError(file, 0, field + ": " + value.dump() + " is not [x, y, w, h]");
  return Box{value[0].get<double>(), value[1].get<double>(), value[2].get<double>(),
             value[3].get<double>()};
}

// Bit k of FrameAnnotation::flags stands for sequence_attributes[k].
bool flagged(const FrameAnnotation& f, std::size_t attribute) {
  return ((f.flags >> attribute) & 1u) != 0;
}
std::uint16_t flag_bit(const std::string& attribute) {
  return static_cast<std::uint16_t>(1u << check_attribute(attribute));
}

// A saved list of the paper's attributes, refused by field when it is not one.
std::set<std::string> attributes_from(const nlohmann::json& list, const std::filesystem::path& file,
                                      const std::string& field) {
  if (!list.is_array()) throw base::InputError(file, 0, field + ": not a list of attributes");
  std::set<std::string> attributes;
  for (const nlohmann::json& a : list) {
    try {
      check_attribute(a.is_string() ? a.get<std::string>() : a.dump());
    } catch (const std::exception& error) {
      throw base::InputError(file, 0, field + ": " + error.what());
    }
    attributes.insert(a.get<std::string>());
  }
  return attributes;
}

}  // namespace

Band suggest_reliable_band(const std::vector<std::array<double, 2>>& weights) {
  double visible = 0.0;
  double infrared = 0.0;
  for (const auto& [v, t] : weights) {
    visible += v;
    infrared += t;
  }
  return infrared > visible ? Band::infrared : Band::visible;
}

std::vector<std::size_t> review_frames(const std::vector<FrameAnnotation>& frames,
                                       const std::vector<double>& confidence) {
  std::vector<std::size_t> review;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const FrameAnnotation& f = frames[k];
    const bool doubted = k > 0 && k < confidence.size() &&
                         std::abs(confidence[k] - confidence[k - 1]) > confidence_jump;
    if (f.absent && !doubted) continue;
    const bool moved =
        k > 0 && !f.absent && !frames[k - 1].absent &&
        (jumps(frames[k - 1].visible, f.visible) || jumps(frames[k - 1].infrared, f.infrared));
    const bool apart = !f.absent && is_valid(f.visible) && is_valid(f.infrared) &&
                       area_overlap(f.visible, f.infrared) < disagreeing_iou;
    if (moved || apart || doubted) review.push_back(k + 1);
  }
  return review;
}

SequenceAnnotation::SequenceAnnotation(const AnnotatedSequence& cut, int width, int height,
                                       Band reliable)
    : cut_(cut), width_(width), height_(height), reliable_(reliable) {
  for (std::size_t k = 0; k < cut.visible.size(); ++k)
    frames_.push_back(FrameAnnotation{cut.visible[k], cut.infrared[k]});
}

const FrameAnnotation& SequenceAnnotation::frame(std::size_t frame) const {
  check_frame(frame, "frame");
  return frames_[frame - 1];
}

void SequenceAnnotation::check_frame(std::size_t frame, const char* field) const {
  if (frame < 1 || frame > frames_.size())
    throw std::invalid_argument(std::string(field) + ": " + std::to_string(frame) +
                                " is outside the sequence's frames 1.." +
                                std::to_string(frames_.size()));
}

void SequenceAnnotation::check_box(const Box& b) const {
  const std::string text = box_json(b).dump();
  if (!is_valid(b)) throw std::invalid_argument("box: " + text + " has no size");
  if (b.x < 1 || b.y < 1 || b.x + b.w - 1 > width_ || b.y + b.h - 1 > height_)
    throw std::invalid_argument("box: " + text + " does not lie inside the " +
                                std::to_string(width_) + "x" + std::to_string(height_) +
                                " frame (1-based x, y)");
}

Box& SequenceAnnotation::in_band(FrameAnnotation& f, Band band) const {
  return band == Band::visible ? f.visible : f.infrared;
}

void SequenceAnnotation::remember() {
  if (undo_.size() == undo_steps) undo_.erase(undo_.begin());
  undo_.push_back({frames_, cut_.attributes});
}

void SequenceAnnotation::set_keyframe(std::size_t frame, const Box& box) {
  check_frame(frame, "frame");
  check_box(box);
  remember();
  FrameAnnotation& f = frames_[frame - 1];
  f.keyframe = true;
  f.absent = false;
  in_band(f, reliable_) = box;
  const Band other = reliable_ == Band::visible ? Band::infrared : Band::visible;
  if (!f.adjusted) in_band(f, other) = box;
}

void SequenceAnnotation::clear_keyframe(std::size_t frame) {
  check_frame(frame, "frame");
  remember();
  frames_[frame - 1].keyframe = false;
}

void SequenceAnnotation::mark_absent(std::size_t frame, bool absent) {
  check_frame(frame, "frame");
  remember();
  frames_[frame - 1].absent = absent;
}

void SequenceAnnotation::fill(const FrameSource* frames, const std::string& tracker) {
  std::vector<std::size_t> keys;
  for (std::size_t k = 0; k < frames_.size(); ++k)
    if (frames_[k].keyframe) keys.push_back(k);
  if (keys.size() < 2)
    throw std::invalid_argument("keyframes: " + std::to_string(keys.size()) +
                                " set; a fill needs two or more");
  remember();
  std::vector<Box> boxes;
  for (FrameAnnotation& f : frames_) boxes.push_back(in_band(f, reliable_));
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    if (frames != nullptr)
      track_between(boxes, keys[i], keys[i + 1], *frames, tracker);
    else
      interpolate_between(boxes, keys[i], keys[i + 1]);
  }
  const Band other = reliable_ == Band::visible ? Band::infrared : Band::visible;
  for (std::size_t k = keys.front(); k <= keys.back(); ++k) {
    FrameAnnotation& f = frames_[k];
    const Box box = f.keyframe ? boxes[k] : in_hundredths(boxes[k]);
    in_band(f, reliable_) = box;
    if (!f.adjusted) in_band(f, other) = box;
  }
}

void SequenceAnnotation::adjust(std::size_t frame, const Box& box) {
  check_frame(frame, "frame");
  check_box(box);
  remember();
  FrameAnnotation& f = frames_[frame - 1];
  in_band(f, reliable_ == Band::visible ? Band::infrared : Band::visible) = box;
  f.adjusted = true;
}

void SequenceAnnotation::tick(const std::string& attribute, bool on) {
  check_attribute(attribute);
  remember();
  if (on)
    cut_.attributes.insert(attribute);
  else
    cut_.attributes.erase(attribute);
}

void SequenceAnnotation::flag(std::size_t frame, const std::string& attribute, bool on) {
  check_frame(frame, "frame");
  const std::uint16_t bit = flag_bit(attribute);
  remember();
  std::uint16_t& flags = frames_[frame - 1].flags;
  flags = static_cast<std::uint16_t>(on ? flags | bit : flags & ~bit);
}

bool SequenceAnnotation::undo() {
  if (undo_.empty()) return false;
  frames_ = std::move(undo_.back().frames);
  cut_.attributes = std::move(undo_.back().attributes);
  undo_.pop_back();
  return true;
}

AnnotatedSequence SequenceAnnotation::as_sequence() const {
  AnnotatedSequence s = cut_;
  for (std::size_t k = 0; k < frames_.size(); ++k) {
    s.visible[k] = frames_[k].absent ? absent_target() : frames_[k].visible;
    s.infrared[k] = frames_[k].absent ? absent_target() : frames_[k].infrared;
  }
  s.stage = std::string("two stages: first in the ") + band_name(reliable_) +
            " band, then adjusted in the other";
  // A frame that shows an attribute makes the sequence show it.
  for (std::size_t a = 0; a < sequence_attributes.size(); ++a) {
    std::vector<bool> on;
    for (const FrameAnnotation& f : frames_) on.push_back(flagged(f, a));
    if (std::find(on.begin(), on.end(), true) == on.end()) continue;
    s.frame_attributes[sequence_attributes[a]] = std::move(on);
    s.attributes.insert(sequence_attributes[a]);
  }
  return s;
}

nlohmann::json SequenceAnnotation::to_json() const {
  nlohmann::json frames = nlohmann::json::array();
  for (const FrameAnnotation& f : frames_) {
    nlohmann::json flags = nlohmann::json::array();
    for (std::size_t a = 0; a < sequence_attributes.size(); ++a)
      if (flagged(f, a)) flags.push_back(sequence_attributes[a]);
    frames.push_back({{"visible", box_json(f.visible)},
                      {"infrared", box_json(f.infrared)},
                      {"keyframe", f.keyframe},
                      {"absent", f.absent},
                      {"adjusted", f.adjusted},
                      {"attributes", flags}});
  }
  return {{"format", save_format},         {"first_frame", cut_.first},
          {"last_frame", cut_.last},       {"reliable", band_name(reliable_)},
          {"attributes", cut_.attributes}, {"frames", frames}};
}

void SequenceAnnotation::save(const std::filesystem::path& file) const {
  base::write_file_atomically(file, to_json().dump() + "\n");
}

void SequenceAnnotation::load(const std::filesystem::path& file) {
  const nlohmann::json saved = base::read_json(file);
  if (saved.value("format", "") != save_format)
    throw base::InputError(file, 0, std::string("format: expected \"") + save_format + "\"");
  const nlohmann::json frames = saved.value("frames", nlohmann::json());
  if (!frames.is_array() || frames.size() != frames_.size())
    throw base::InputError(file, 0,
                           "frames: expected " + std::to_string(frames_.size()) + " entries");
  std::vector<FrameAnnotation> loaded;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const std::string field = "frames[" + std::to_string(k) + "]";
    const nlohmann::json& f = frames[k];
    if (!f.is_object()) throw base::InputError(file, 0, field + ": not an object");
    loaded.push_back({box_from(f.value("visible", nlohmann::json()), file, field + ".visible"),
                      box_from(f.value("infrared", nlohmann::json()), file, field + ".infrared"),
                      f.value("keyframe", false), f.value("absent", false),
                      f.value("adjusted", false), 0});
    // Saves from before per-frame attributes have none.
    for (const std::string& a : attributes_from(f.value("attributes", nlohmann::json::array()),
                                                file, field + ".attributes"))
      loaded.back().flags = static_cast<std::uint16_t>(loaded.back().flags | flag_bit(a));
  }
  const std::set<std::string> attributes =
      attributes_from(saved.value("attributes", nlohmann::json::array()), file, "attributes");
  remember();
  frames_ = std::move(loaded);
  cut_.attributes = std::move(attributes);
}

}  // namespace rgbt::op
