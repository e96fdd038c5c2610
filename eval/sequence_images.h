// A benchmark sequence's image files per modality, decoded into the frames trackers read, and
// written.
#pragma once

#include <filesystem>
#include <vector>

#include "tracker/tracker.h"

namespace rgbt::eval {

// The image files of a sequence folder: visible/ (or GTOT's v/) and infrared/ (or i/), sorted by
// name. Either may be absent, not both.
struct SequenceFiles {
  std::filesystem::path directory;
  std::vector<std::filesystem::path> visible;
  std::vector<std::filesystem::path> infrared;

  std::size_t frames() const;  // the shorter modality's count when both exist
};

SequenceFiles find_sequence_files(const std::filesystem::path& directory);

// Decodes frame `index`: visible as 8-bit BGR, infrared as 8-bit grey (16-bit thermal is
// stretched over its own range). Throws naming the file when it cannot be decoded.
FrameSet decode_frame(const SequenceFiles& files, std::size_t index);

// Writes a lossless PNG; throws naming the file when it cannot.
void write_png(const std::filesystem::path& file, const cv::Mat& image);

}  // namespace rgbt::eval
