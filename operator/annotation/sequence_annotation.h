// One sequence's annotation as a person builds it: stage one's boxes in the reliable band with
// keyframes, fills and absent marks, stage two's adjustments in the other band, the attributes,
// undo, and the file it is saved to (docs/annotation.md).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "operator/annotation/dataset_export.h"
#include "operator/annotation/keyframe_fill.h"

namespace rgbt::op {

enum class Band { visible, infrared };

struct FrameAnnotation {
  Box visible;
  Box infrared;
  bool keyframe = false;
  bool absent = false;    // the target is out of view or fully occluded: no box is scored
  bool adjusted = false;  // stage two moved this frame's box in the less reliable band
  // The attributes a person flagged on this frame: bit k is sequence_attributes[k].
  std::uint16_t flags = 0;

  bool operator==(const FrameAnnotation&) const = default;
};

// The band whose descriptor the tracker weighed more over the run, from per-frame modality
// weights (visible, infrared) as `track --json` writes them: the paper annotates stage one in
// the more reliable band.
Band suggest_reliable_band(const std::vector<std::array<double, 2>>& weights);

// Frames (1-based) to look at before export: where a band's box moves more than the paper's
// fast-motion step (20 px between centres) from the frame before, where the two bands' boxes
// overlap less than half (IoU < 0.5, the benchmarks' usual success threshold), and, given the
// tracker's recorded confidence per frame, where it moves by more than 0.5 from the frame
// before: half the way between SGT's score of the learned target (about 1) and of unrelated
// content (about 0; docs/sgt.md, "Learning gate").
std::vector<std::size_t> review_frames(const std::vector<FrameAnnotation>& frames,
                                       const std::vector<double>& confidence = {});

class SequenceAnnotation {
 public:
  // Starts from a cut's boxes as they stand; `width` × `height` is the frame boxes must lie in.
  SequenceAnnotation(const AnnotatedSequence& cut, int width, int height, Band reliable);

  std::size_t frames() const { return frames_.size(); }
  // `frame` is 1-based throughout, like the box files; out of range is refused by name.
  const FrameAnnotation& frame(std::size_t frame) const;
  Band reliable() const { return reliable_; }
  const std::set<std::string>& attributes() const { return cut_.attributes; }

  // Stage one: the box in the reliable band at a keyframe; the other band follows wherever
  // stage two has not adjusted it.
  void set_keyframe(std::size_t frame, const Box& box);
  void clear_keyframe(std::size_t frame);
  void mark_absent(std::size_t frame, bool absent);
  // Fills every frame between neighbouring keyframes (absent frames keep their mark): by the
  // tracker both ways when `frames` is given, else by interpolation.
  void fill(const FrameSource* frames, const std::string& tracker = "sgt");
  // Stage two: the box in the other band, flagged adjusted.
  void adjust(std::size_t frame, const Box& box);
  void tick(const std::string& attribute, bool on);
  // An attribute on one frame (the paper's table is per sequence; a frame's flag says where).
  void flag(std::size_t frame, const std::string& attribute, bool on);
  // Takes back the last change; false when there is none.
  bool undo();

  // The cut as the export takes it: absent frames hold no box.
  AnnotatedSequence as_sequence() const;
  nlohmann::json to_json() const;
  // Written atomically (temporary, fsync, rename): a kill mid-save leaves the previous save.
  void save(const std::filesystem::path& file) const;
  // Reads a save back, refusing by field what does not fit this annotation's cut.
  void load(const std::filesystem::path& file);

 private:
  void check_frame(std::size_t frame, const char* field) const;
  void check_box(const Box& box) const;
  void remember();
  Box& in_band(FrameAnnotation& f, Band band) const;

  AnnotatedSequence cut_;
  int width_;
  int height_;
  Band reliable_;
  std::vector<FrameAnnotation> frames_;
  struct State {
    std::vector<FrameAnnotation> frames;
    std::set<std::string> attributes;
  };
  std::vector<State> undo_;
};

}  // namespace rgbt::op
