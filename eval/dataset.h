// Benchmark datasets: ground truth, sequence lists and attributes in the RGBT234, GTOT and LasHeR
// layouts.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "tracker/box.h"

namespace rgbt::eval {

enum class Protocol { rgbt234, gtot, lasher };

std::string to_string(Protocol protocol);
Protocol protocol_from_string(const std::string& name);

// One sequence's ground truth. RGBT234 and GTOT annotate each modality on its own; LasHeR and
// single-modality sequences have one box per frame, held in `visible` with `infrared` empty.
struct SequenceTruth {
  std::string name;
  std::filesystem::path directory;  // where the sequence's files live
  std::vector<Box> visible;
  std::vector<Box> infrared;

  // The longer modality's count: RGBT234's kite2 has one infrared row fewer than visible rows,
  // and the toolkit scores that frame on the visible box alone.
  std::size_t frames() const;
};

struct Dataset {
  Protocol protocol = Protocol::rgbt234;
  std::filesystem::path root;
  std::vector<SequenceTruth> sequences;
  // Attribute name → the sequences that carry it.
  std::map<std::string, std::set<std::string>> attributes;
};

struct DatasetOptions {
  std::optional<Protocol> protocol;                 // detected from the layout when absent
  std::optional<std::filesystem::path> sequences;   // a list of names, one per line
  std::optional<std::filesystem::path> attributes;  // <ATTR>.txt + SequencesName.txt
  // How many leading frames of an RGBT234 sequence folder count (0: all): an interrupted
  // capture session's complete frames, whatever its files hold past them.
  std::function<std::size_t(const std::filesystem::path&)> first_frames;
};

// Accepts the dataset folder itself or one holding a `gt/` folder of annotations.
Dataset load_dataset(const std::filesystem::path& directory, const DatasetOptions& options = {});

// Reads one sequence folder in the RGBT234 layout (visible.txt, optional infrared.txt); a nonzero
// `first_frames` reads only that many rows of each band, before the bands are compared.
SequenceTruth load_rgbt234_sequence(const std::filesystem::path& directory,
                                    std::size_t first_frames = 0);

std::optional<Protocol> detect_protocol(const std::filesystem::path& annotations);

// Ground truth of one sequence folder, if it has any: RGBT234 (visible.txt, infrared.txt),
// GTOT (groundTruth_v.txt, groundTruth_i.txt) or LasHeR (init.txt alone).
// `first_frames` as load_rgbt234_sequence takes it.
std::optional<SequenceTruth> load_sequence_truth(const std::filesystem::path& directory,
                                                 Protocol& protocol, std::size_t first_frames = 0);

// The box a run starts from: the first row of init.txt, else of the ground truth.
Box initial_box(const std::filesystem::path& directory, const std::optional<SequenceTruth>& truth);

}  // namespace rgbt::eval
