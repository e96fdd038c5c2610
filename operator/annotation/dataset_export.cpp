// Cuts a source into sequences and writes them as a dataset in one of the benchmarks' layouts.
#include "operator/annotation/dataset_export.h"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <map>
#include <stdexcept>

#include "base/atomic_file.h"
#include "base/input_error.h"
#include "base/utc_time.h"
#include "eval/box_file.h"
#include "eval/sequence_images.h"
#include "operator/annotation/attribute_suggestions.h"
#include "rig/session_folder.h"

namespace rgbt::op {

using rig::complete_frames;
using rig::is_session;
using rig::session_text_files;
using rig::tracker_record;
namespace fs = std::filesystem;
namespace {

std::string frame_range(std::size_t frames) { return "1.." + std::to_string(frames); }

// Where a layout keeps a sequence's images, visible then infrared.
std::pair<const char*, const char*> image_folders(eval::Protocol layout) {
  return layout == eval::Protocol::gtot ? std::pair{"v", "i"} : std::pair{"visible", "infrared"};
}

// A hard link costs no space on a few hundred thousand frames; a copy where links cannot go
// (another file system).
void place_image(const fs::path& from, const fs::path& to) {
  std::error_code error;
  fs::create_hard_link(from, to, error);
  if (error) fs::copy_file(from, to);
}

void place_images(const std::vector<fs::path>& images, std::size_t first, std::size_t last,
                  const fs::path& folder) {
  if (images.empty()) return;
  fs::create_directories(folder);
  for (std::size_t k = first; k <= last; ++k) {
    const fs::path& from = images[k - 1];
    char name[32];
    std::snprintf(name, sizeof name, "%05zu", k - first + 1);
    // The band's letter as the session names it (00001v.png), so a reader sorts them alike.
    const std::string stem = from.stem().string();
    place_image(from, folder / (name + stem.substr(stem.size() - 1) + from.extension().string()));
  }
}

std::vector<Box> as_corners(const std::vector<Box>& boxes) {
  std::vector<Box> corners;
  corners.reserve(boxes.size());
  for (const Box& b : boxes) corners.push_back(Box{b.x, b.y, b.x + b.w, b.y + b.h});
  return corners;
}

// LasHeR writes an absent target as zeros (its toolkit takes any value <= 0 for absent).
std::vector<Box> lasher_boxes(std::vector<Box> boxes) {
  for (Box& b : boxes)
    if (!is_finite(b)) b = Box{};
  return boxes;
}

void write_box_files(const fs::path& folder, eval::Protocol layout, const AnnotatedSequence& s) {
  switch (layout) {
    case eval::Protocol::rgbt234:
      eval::write_boxes(folder / "visible.txt", s.visible);
      eval::write_boxes(folder / "infrared.txt", s.infrared);
      return;
    case eval::Protocol::gtot:
      eval::write_boxes(folder / "groundTruth_v.txt", as_corners(s.visible));
      eval::write_boxes(folder / "groundTruth_i.txt", as_corners(s.infrared));
      eval::write_boxes(folder / "init.txt", {s.visible.front()});
      return;
    case eval::Protocol::lasher:
      // LasHeR has one box per frame for both bands: stage one's, in the reliable band.
      eval::write_boxes(folder / "init.txt", lasher_boxes(s.visible));
      return;
  }
}

// turntable.txt's first `frames` angles; read_session has checked every line is a number.
std::vector<double> read_table_record(const fs::path& file, std::size_t frames) {
  std::ifstream in(file);
  std::vector<double> degrees;
  std::string line;
  while (degrees.size() < frames && std::getline(in, line)) degrees.push_back(std::stod(line));
  return degrees;
}

// tracker.txt's first `frames` lines (confidence, visible weight, infrared weight; the tracker's
// state after them, where a capture recorded it, is not used here), into `source`; read_session
// has checked every line is three numbers and perhaps a state.
void read_tracker_record(const fs::path& file, std::size_t frames, AnnotationSource& source) {
  std::ifstream in(file);
  std::string line;
  while (source.confidence.size() < frames && std::getline(in, line)) {
    std::array<double, 3> numbers{};
    std::size_t at = 0;
    for (double& number : numbers) {
      std::size_t used = 0;
      number = std::stod(line.substr(at), &used);
      at += used + 1;
    }
    source.confidence.push_back(numbers[0]);
    source.modality_weights.push_back({numbers[1], numbers[2]});
  }
}

// box_luma of each box on its CCD picture (frames from `first` of the source), up to and with
// the first dark one: LI is suggested at the first, so the pictures after it are not read.
std::vector<double> lumas_until_dark(const AnnotationSource& source, std::size_t first,
                                     const std::vector<Box>& boxes) {
  std::vector<double> luma;
  if (source.visible_images.empty()) return luma;
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    luma.push_back(picture_box_luma(source.visible_images[first - 1 + k], boxes[k]));
    if (luma.back() < low_illumination_luma) break;
  }
  return luma;
}

std::string suggestions_yaml(const std::map<std::string, std::size_t>& suggested) {
  std::string yaml = "{";
  for (const auto& [attribute, frame] : suggested)
    yaml += (yaml.size() > 1 ? ", " : "") + attribute + ": " + std::to_string(frame);
  return yaml + "}";
}

std::string side_file(const AnnotationSource& source, const AnnotatedSequence& s,
                      const ExportRecord& record) {
  return "# rgbt-rig annotation record (docs/annotation.md): who, when and which stage made "
         "this sequence's boxes\n"
         "source: " +
         fs::absolute(source.folder).string() +
         "\nsource_is_session: " + (source.session ? "true" : "false") +
         "\nfirst_frame: " + std::to_string(s.first) + "\nlast_frame: " + std::to_string(s.last) +
         "\nstage: " + s.stage + "\nsuggested_attributes: " + suggestions_yaml(s.suggested) +
         "  # attribute: first frame showing it\nannotator: " + record.annotator +
         "\nexported_at: " + record.exported_at + "\n";
}

void write_lines(const fs::path& file, const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  base::write_file_atomically(file, text);
}

// frame_attributes/<ATTR>.txt, one 0/1 a line per frame, for each attribute a person flagged on
// some frame of the sequence.
void write_frame_attributes(const fs::path& folder, const AnnotatedSequence& s) {
  for (const auto& [attribute, on] : s.frame_attributes) {
    std::vector<std::string> flags;
    for (const bool flagged : on) flags.push_back(flagged ? "1" : "0");
    write_lines(folder / "frame_attributes" / (attribute + ".txt"), flags);
  }
}

// attributes/<ATTR>.txt, one 0/1 a line in the order of attributes/SequencesName.txt.
void write_attributes(const fs::path& root, const std::vector<AnnotatedSequence>& sequences) {
  std::vector<std::string> names;
  for (const AnnotatedSequence& s : sequences) names.push_back(s.name);
  write_lines(root / "attributes" / "SequencesName.txt", names);
  for (const char* attribute : sequence_attributes) {
    std::vector<std::string> flags;
    for (const AnnotatedSequence& s : sequences)
      flags.push_back(s.attributes.count(attribute) ? "1" : "0");
    write_lines(root / "attributes" / (std::string(attribute) + ".txt"), flags);
  }
}

// The list a layout's readers take the sequences' order from.
fs::path sequence_list(const fs::path& root, eval::Protocol layout) {
  switch (layout) {
    case eval::Protocol::rgbt234:
      return root / "attributes" / "SequencesName.txt";
    case eval::Protocol::gtot:
      return root / "SequencesName.txt";
    case eval::Protocol::lasher:
      return root / "test_sequences.txt";
  }
  return {};
}

void check_names(const fs::path& out, const std::vector<AnnotatedSequence>& sequences) {
  if (sequences.empty()) throw std::invalid_argument(out.string() + ": no sequences to export");
  std::set<std::string> seen;
  for (const AnnotatedSequence& s : sequences) {
    if (s.name.empty() || s.name.find('/') != std::string::npos || s.name.front() == '.')
      throw std::invalid_argument("sequence name \"" + s.name + "\" is no folder name");
    if (!seen.insert(s.name).second)
      throw std::invalid_argument("sequence name " + s.name + " given twice");
    for (const std::string& attribute : s.attributes) check_attribute(attribute);
  }
}

}  // namespace

std::size_t check_attribute(const std::string& name) {
  const auto known = std::find(sequence_attributes.begin(), sequence_attributes.end(), name);
  if (known != sequence_attributes.end())
    return static_cast<std::size_t>(known - sequence_attributes.begin());
  std::string list;
  for (const char* a : sequence_attributes) list += std::string(list.empty() ? "" : " ") + a;
  throw std::invalid_argument("attribute \"" + name + "\" is none of the paper's: " + list);
}

AnnotationSource read_annotation_source(const fs::path& folder) {
  AnnotationSource source;
  // "walk-01/" names walk-01: its cuts are named after it.
  source.folder = folder.has_filename() ? folder : folder.parent_path();
  source.session = is_session(folder);
  const std::size_t frames = source.session ? complete_frames(folder, "annotate") : 0;
  const eval::SequenceTruth truth = eval::load_rgbt234_sequence(folder, frames);
  const eval::SequenceFiles files = eval::find_sequence_files(folder);
  source.visible = truth.visible;
  source.infrared = truth.infrared.empty() ? truth.visible : truth.infrared;
  source.infrared.resize(source.visible.size(), source.infrared.back());
  for (const auto& [images, band] :
       {std::pair{&files.visible, "visible/"}, std::pair{&files.infrared, "infrared/"}}) {
    if (!images->empty() && images->size() < source.frames())
      throw base::InputError(folder / band, 0,
                             std::to_string(images->size()) + " images for " +
                                 std::to_string(source.frames()) + " boxes");
  }
  if (source.session) {
    source.table_deg = read_table_record(folder / "turntable.txt", frames);
    const fs::path tracker = folder / session_text_files[tracker_record];
    if (fs::exists(tracker)) read_tracker_record(tracker, frames, source);
  }
  source.visible_images = files.visible;
  source.infrared_images = files.infrared;
  return source;
}

std::pair<std::size_t, std::size_t> parse_cut(const std::string& text) {
  const std::size_t dash = text.find('-');
  try {
    if (dash == std::string::npos) throw std::invalid_argument("");
    std::size_t used = 0;
    const std::size_t first = std::stoul(text.substr(0, dash), &used);
    if (used != dash) throw std::invalid_argument("");
    const std::string rest = text.substr(dash + 1);
    const std::size_t last = std::stoul(rest, &used);
    if (used != rest.size()) throw std::invalid_argument("");
    return {first, last};
  } catch (const std::exception&) {
    throw std::invalid_argument("cut \"" + text + "\": expected FIRST-LAST, frame numbers from 1");
  }
}

AnnotatedSequence cut_sequence(const AnnotationSource& source, std::size_t first, std::size_t last,
                               bool measure_light) {
  const std::string range =
      " (" + source.folder.string() + " has frames " + frame_range(source.frames()) + ")";
  if (first < 1 || first > source.frames())
    throw std::invalid_argument("cut first frame " + std::to_string(first) + " is outside" + range);
  if (last < first)
    throw std::invalid_argument("cut last frame " + std::to_string(last) +
                                " is before its first frame " + std::to_string(first));
  if (last > source.frames())
    throw std::invalid_argument("cut last frame " + std::to_string(last) + " is outside" + range);
  AnnotatedSequence s;
  s.name = source.folder.filename().string();
  s.first = first;
  s.last = last;
  s.visible = frames_of(source.visible, first, last);
  s.infrared = frames_of(source.infrared, first, last);
  s.suggested = suggest_attributes(
      s.visible, frames_of(source.table_deg, first, last),
      measure_light ? lumas_until_dark(source, first, s.visible) : std::vector<double>{});
  s.stage = source.session ? "first, by the tracker during capture, not reviewed"
                           : "as found in the source folder";
  return s;
}

ExportRecord export_record_now() {
  const char* user = std::getenv("USER");
  return {user != nullptr && *user != '\0' ? user : "unknown", base::utc_now()};
}

AnnotatedSequence named_cut(const AnnotationSource& source, std::size_t first, std::size_t last,
                            bool measure_light) {
  AnnotatedSequence s = cut_sequence(source, first, last, measure_light);
  s.name += "-" + std::to_string(first) + "-" + std::to_string(last);
  return s;
}

void export_dataset(const fs::path& out, eval::Protocol layout, const AnnotationSource& source,
                    const std::vector<AnnotatedSequence>& sequences, const ExportRecord& record) {
  check_names(out, sequences);
  if (fs::exists(out))
    throw std::invalid_argument(out.string() + ": exists; an export writes a new folder");
  const fs::path parent = fs::absolute(out).parent_path();
  // As `capture --out` does, the folders leading to the export are made.
  std::error_code error;
  fs::create_directories(parent, error);
  if (!fs::is_directory(parent))
    throw base::InputError(parent, 0, "cannot make the folder to export into");
  const fs::path building =
      parent / ("." + out.filename().string() + ".partial-" + std::to_string(::getpid()));
  fs::remove_all(building);
  const auto [visible_folder, infrared_folder] = image_folders(layout);
  std::vector<std::string> names;
  for (const AnnotatedSequence& s : sequences) {
    const fs::path folder = building / "gt" / s.name;
    place_images(source.visible_images, s.first, s.last, folder / visible_folder);
    place_images(source.infrared_images, s.first, s.last, folder / infrared_folder);
    write_box_files(folder, layout, s);
    write_frame_attributes(folder, s);
    base::write_file_atomically(folder / "annotation.yaml", side_file(source, s, record));
    names.push_back(s.name);
  }
  write_attributes(building, sequences);
  if (layout != eval::Protocol::rgbt234) write_lines(sequence_list(building, layout), names);
  fs::rename(building, out);
}

}  // namespace rgbt::op
