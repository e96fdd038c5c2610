// A capture session (or any RGBT234 sequence) cut into annotated sequences and exported as a
// benchmark dataset in the RGBT234, GTOT or LasHeR layout (docs/annotation.md).
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "eval/dataset.h"
#include "tracker/box.h"

namespace rgbt::op {

// The paper's attribute table (RGBT234, Table 2), in its order. The released RGBT234 files
// name scale variation SC.txt; the export writes the paper's SV.
inline constexpr std::array<const char*, 12> sequence_attributes = {
    "NO", "PO", "HO", "LI", "LR", "TC", "DEF", "FM", "SV", "MB", "CM", "BC"};

// Throws std::invalid_argument naming `name` and the twelve when it is none of them; else its
// place among them.
std::size_t check_attribute(const std::string& name);

// A source's frames, as an annotation starts from them: the complete frames of a session, or
// every frame of a sequence folder, with the boxes its visible.txt and infrared.txt hold.
struct AnnotationSource {
  std::filesystem::path folder;
  bool session = false;  // written by `rgbt-rig capture`: its boxes are the tracker's
  std::vector<std::filesystem::path> visible_images;
  std::vector<std::filesystem::path> infrared_images;
  std::vector<Box> visible;
  std::vector<Box> infrared;
  std::vector<double> table_deg;  // the turntable's angle per frame; empty without a record
  // The tracker's own record per frame (a session's tracker.txt); empty without one.
  std::vector<double> confidence;
  std::vector<std::array<double, 2>> modality_weights;  // (visible, infrared)

  std::size_t frames() const { return visible.size(); }
};

// Frames first..last (1-based, inclusive) of a per-frame record of a source; a record the source
// does not have (empty) stays empty.
template <typename Value>
std::vector<Value> frames_of(const std::vector<Value>& record, std::size_t first,
                             std::size_t last) {
  if (record.empty()) return {};
  return {record.begin() + static_cast<std::ptrdiff_t>(first - 1),
          record.begin() + static_cast<std::ptrdiff_t>(last)};
}

// Reads a source without writing to it; refuses, naming the file, a folder whose images are
// fewer than its boxes.
AnnotationSource read_annotation_source(const std::filesystem::path& folder);

// One sequence of the export: frames first..last (1-based, inclusive) of its source.
struct AnnotatedSequence {
  std::string name;
  std::size_t first = 1;
  std::size_t last = 0;
  std::vector<Box> visible;  // one box per frame of the cut
  std::vector<Box> infrared;
  std::set<std::string> attributes;
  // Attribute → one flag per frame of the cut, for those a person flagged on some frame.
  std::map<std::string, std::vector<bool>> frame_attributes;
  std::map<std::string, std::size_t> suggested;  // attribute → first frame (of the cut) showing it
  std::string stage;                             // which stage made these boxes, for the side file
};

// The cut first..last of `source`, boxes as they stand, its attributes suggested from the
// visible band's boxes and the turntable record, and with `measure_light` LI from the CCD's
// pictures too (each read in turn up to the first dark box: a bright cut's are all read); or a
// std::invalid_argument naming the field (`first`, `last`) and the source's frame range.
AnnotatedSequence cut_sequence(const AnnotationSource& source, std::size_t first, std::size_t last,
                               bool measure_light = false);

// The same, named SOURCE-FIRST-LAST, which keeps the names of one source's cuts apart.
AnnotatedSequence named_cut(const AnnotationSource& source, std::size_t first, std::size_t last,
                            bool measure_light = false);

// "FIRST-LAST" → a cut, or std::invalid_argument naming the text.
std::pair<std::size_t, std::size_t> parse_cut(const std::string& text);

struct ExportRecord {
  std::string annotator;    // who: the user who ran the export
  std::string exported_at;  // when: UTC, ISO 8601
};

// An export made now by the user running it ($USER, else "unknown").
ExportRecord export_record_now();

// Writes `sequences` of `source` as a dataset at `out` in `layout`. The dataset is built in a
// hidden sibling folder and renamed into place at the end: a kill leaves no partial dataset at
// `out`. Refuses an `out` that exists, and sequence names that repeat. Each sequence gets
// `annotation.yaml` (source, frame range, stage, who, when); the box files hold boxes only.
void export_dataset(const std::filesystem::path& out, eval::Protocol layout,
                    const AnnotationSource& source, const std::vector<AnnotatedSequence>& sequences,
                    const ExportRecord& record);

}  // namespace rgbt::op
