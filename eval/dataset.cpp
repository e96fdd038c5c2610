// Finds a dataset's sequences and reads their ground truth and attributes, naming what is wrong.
#include "eval/dataset.h"

#include <algorithm>
#include <fstream>

#include "base/input_error.h"
#include "eval/box_file.h"

namespace rgbt::eval {
namespace fs = std::filesystem;
namespace {

// One name a line, blanks dropped; with `lines`, the line each name was on.
std::vector<std::string> read_names(const fs::path& file, std::vector<int>* lines = nullptr) {
  std::ifstream in(file);
  if (!in) throw base::InputError(file, 0, "cannot open sequence list");
  std::vector<std::string> names;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    if (++line_number == 1) drop_byte_order_mark(line);
    line.erase(std::remove_if(line.begin(), line.end(),
                              [](char c) { return std::isspace(static_cast<unsigned char>(c)); }),
               line.end());
    if (line.empty()) continue;
    names.push_back(line);
    if (lines != nullptr) lines->push_back(line_number);
  }
  return names;
}

// A sequence listed twice would be scored twice and weigh double in every average.
std::vector<std::string> read_sequence_list(const fs::path& file) {
  std::vector<int> lines;
  const std::vector<std::string> names = read_names(file, &lines);
  std::map<std::string, int> first;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto [seen, fresh] = first.emplace(names[i], lines[i]);
    if (!fresh)
      throw base::InputError(file, lines[i],
                             "sequence " + names[i] + " listed twice (first on line " +
                                 std::to_string(seen->second) + ")");
  }
  return names;
}

// The toolkits score each frame on the boxes both modalities give it: a modality that is an empty
// file or ends more than RGBT234's kite2 does (one row short) is a broken annotation, not a
// sequence to drop or to score on one band.
void check_truth(const SequenceTruth& truth, const fs::path& visible, const fs::path& infrared) {
  if (truth.visible.empty()) throw base::InputError(visible, 0, "no boxes: an empty ground truth");
  if (infrared.empty()) return;
  if (truth.infrared.empty())
    throw base::InputError(infrared, 0, "no boxes: an empty ground truth");
  const std::size_t v = truth.visible.size();
  const std::size_t i = truth.infrared.size();
  if (std::max(v, i) - std::min(v, i) > 1)
    throw base::InputError(infrared, 0,
                           "has " + std::to_string(i) + " rows but " + visible.string() + " has " +
                               std::to_string(v) +
                               ": the two annotations differ by more than a row");
}

fs::path annotations_root(const fs::path& directory) {
  if (!fs::is_directory(directory))
    throw base::InputError(directory, 0, "dataset folder not found");
  return fs::is_directory(directory / "gt") ? directory / "gt" : directory;
}

// The order the dataset's authors list, else the folder's entries sorted by name.
std::vector<std::string> sequence_names(const fs::path& root, const fs::path& annotations,
                                        Protocol protocol, const DatasetOptions& options) {
  if (options.sequences) return read_sequence_list(*options.sequences);
  for (const char* list : {"SequencesName.txt", "test_sequences.txt", "list.txt"}) {
    for (const fs::path& where : {root, annotations}) {
      if (fs::is_regular_file(where / list)) return read_sequence_list(where / list);
    }
  }
  std::vector<std::string> names;
  for (const fs::directory_entry& entry : fs::directory_iterator(annotations)) {
    const bool flat = protocol == Protocol::lasher && entry.path().extension() == ".txt";
    if (flat || entry.is_directory()) names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

SequenceTruth load_gtot_sequence(const fs::path& directory) {
  SequenceTruth truth;
  truth.name = directory.filename().string();
  truth.directory = directory;
  truth.visible = read_corner_boxes(directory / "groundTruth_v.txt");
  truth.infrared = read_corner_boxes(directory / "groundTruth_i.txt");
  check_truth(truth, directory / "groundTruth_v.txt", directory / "groundTruth_i.txt");
  return truth;
}

// LasHeR ships one shared box per frame: flat `<seq>.txt`, or `<seq>/init.txt` beside images.
SequenceTruth load_lasher_sequence(const fs::path& annotations, const std::string& name) {
  SequenceTruth truth;
  truth.name = name;
  const fs::path flat = annotations / (name + ".txt");
  truth.directory = fs::is_regular_file(flat) ? annotations : annotations / name;
  const fs::path file = fs::is_regular_file(flat) ? flat : annotations / name / "init.txt";
  truth.visible = read_boxes(file, Sizes::any);
  check_truth(truth, file, {});
  // LasHeR marks an absent target with any value <= 0, a corner at 0 included.
  for (Box& b : truth.visible) {
    if (b.x <= 0.0 || b.y <= 0.0 || b.w <= 0.0 || b.h <= 0.0) b = absent_target();
  }
  return truth;
}

std::map<std::string, std::set<std::string>> load_attributes(const fs::path& directory) {
  const fs::path names_file = directory / "SequencesName.txt";
  const std::vector<std::string> names = read_names(names_file);
  std::map<std::string, std::set<std::string>> attributes;
  for (const fs::directory_entry& entry : fs::directory_iterator(directory)) {
    if (entry.path().extension() != ".txt" || entry.path() == names_file) continue;
    const std::string attribute = entry.path().stem().string();
    const std::vector<std::string> flags = read_names(entry.path());
    if (flags.size() != names.size()) {
      throw base::InputError(entry.path(), 0,
                             "has " + std::to_string(flags.size()) + " rows but " +
                                 names_file.string() + " lists " + std::to_string(names.size()) +
                                 " sequences");
    }
    std::set<std::string>& with = attributes[attribute];
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (flags[i] != "0" && flags[i] != "1") {
        throw base::InputError(entry.path(), static_cast<int>(i + 1),
                               "expected 0 or 1, got " + flags[i]);
      }
      if (flags[i] == "1") with.insert(names[i]);
    }
  }
  return attributes;
}

}  // namespace

std::string to_string(Protocol protocol) {
  switch (protocol) {
    case Protocol::rgbt234:
      return "rgbt234";
    case Protocol::gtot:
      return "gtot";
    case Protocol::lasher:
      return "lasher";
  }
  return "unknown";
}

Protocol protocol_from_string(const std::string& name) {
  if (name == "rgbt234") return Protocol::rgbt234;
  if (name == "gtot") return Protocol::gtot;
  if (name == "lasher") return Protocol::lasher;
  throw std::invalid_argument("unknown protocol \"" + name +
                              "\": expected rgbt234, gtot or lasher");
}

std::size_t SequenceTruth::frames() const { return std::max(visible.size(), infrared.size()); }

SequenceTruth load_rgbt234_sequence(const fs::path& directory, std::size_t first_frames) {
  SequenceTruth truth;
  truth.name = directory.filename().string();
  truth.directory = directory;
  truth.visible = read_truth_boxes(directory / "visible.txt", first_frames);
  const bool infrared = fs::is_regular_file(directory / "infrared.txt");
  if (infrared) truth.infrared = read_truth_boxes(directory / "infrared.txt", first_frames);
  check_truth(truth, directory / "visible.txt", infrared ? directory / "infrared.txt" : fs::path());
  return truth;
}

std::optional<Protocol> detect_protocol(const fs::path& annotations) {
  for (const fs::directory_entry& entry : fs::directory_iterator(annotations)) {
    const fs::path& p = entry.path();
    if (entry.is_directory()) {
      if (fs::is_regular_file(p / "groundTruth_v.txt")) return Protocol::gtot;
      if (fs::is_regular_file(p / "visible.txt")) return Protocol::rgbt234;
      if (fs::is_regular_file(p / "init.txt")) return Protocol::lasher;
    }
  }
  for (const fs::directory_entry& entry : fs::directory_iterator(annotations)) {
    if (entry.path().extension() == ".txt") return Protocol::lasher;
  }
  return std::nullopt;
}

std::optional<SequenceTruth> load_sequence_truth(const fs::path& directory, Protocol& protocol,
                                                 std::size_t first_frames) {
  if (fs::is_regular_file(directory / "visible.txt")) {
    protocol = Protocol::rgbt234;
    return load_rgbt234_sequence(directory, first_frames);
  }
  if (fs::is_regular_file(directory / "groundTruth_v.txt")) {
    protocol = Protocol::gtot;
    return load_gtot_sequence(directory);
  }
  if (fs::is_regular_file(directory / "init.txt")) {
    protocol = Protocol::lasher;
    return load_lasher_sequence(directory.parent_path(), directory.filename().string());
  }
  return std::nullopt;
}

Box initial_box(const fs::path& directory, const std::optional<SequenceTruth>& truth) {
  const fs::path init = directory / "init.txt";
  const std::vector<Box> boxes = fs::is_regular_file(init) ? read_boxes(init)
                                 : truth                   ? truth->visible
                                                           : std::vector<Box>{};
  if (boxes.empty() || !is_valid(boxes.front())) {
    throw base::InputError(fs::is_regular_file(init) ? init : directory, 1,
                           "no valid first box to start from (init.txt or visible.txt)");
  }
  return boxes.front();
}

Dataset load_dataset(const fs::path& directory, const DatasetOptions& options) {
  const fs::path annotations = annotations_root(directory);
  Dataset dataset;
  dataset.root = directory;
  const std::optional<Protocol> detected =
      options.protocol ? options.protocol : detect_protocol(annotations);
  if (!detected) {
    throw base::InputError(directory, 0,
                           "no sequences found: expected SEQ/visible.txt (RGBT234), "
                           "SEQ/groundTruth_v.txt (GTOT) or SEQ.txt (LasHeR)");
  }
  dataset.protocol = *detected;
  for (const std::string& name :
       sequence_names(directory, annotations, dataset.protocol, options)) {
    switch (dataset.protocol) {
      case Protocol::rgbt234:
        dataset.sequences.push_back(load_rgbt234_sequence(
            annotations / name,
            options.first_frames ? options.first_frames(annotations / name) : 0));
        break;
      case Protocol::gtot:
        dataset.sequences.push_back(load_gtot_sequence(annotations / name));
        break;
      case Protocol::lasher:
        dataset.sequences.push_back(load_lasher_sequence(annotations, name));
        break;
    }
  }
  const fs::path attributes = options.attributes.value_or(directory / "attributes");
  if (options.attributes || fs::is_directory(attributes)) {
    dataset.attributes = load_attributes(attributes);
  }
  return dataset;
}

}  // namespace rgbt::eval
