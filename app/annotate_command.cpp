// `rgbt-rig annotate SOURCE --export DIR`: a session or sequence, whole or cut, exported as a
// benchmark dataset without a browser (docs/annotation.md).
#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "app/annotation/dataset_export.h"
#include "app/commands.h"
#include "base/utc_time.h"

namespace rgbt::app {
namespace {

struct AnnotateOptions {
  std::string source;
  std::string out;
  std::string layout = "rgbt234";
  std::vector<std::string> cuts;
  std::vector<std::string> attributes;
};

// A session with no cuts is one sequence, its boxes as they stand; each cut is named after its
// source and frame range, which keeps the names of one session's cuts apart.
std::vector<AnnotatedSequence> sequences_of(const AnnotateOptions& options,
                                            const AnnotationSource& source) {
  std::vector<AnnotatedSequence> sequences;
  if (options.cuts.empty()) sequences.push_back(cut_sequence(source, 1, source.frames()));
  for (const std::string& text : options.cuts) {
    const auto [first, last] = parse_cut(text);
    AnnotatedSequence s = cut_sequence(source, first, last);
    s.name += "-" + std::to_string(first) + "-" + std::to_string(last);
    sequences.push_back(std::move(s));
  }
  for (AnnotatedSequence& s : sequences)
    s.attributes.insert(options.attributes.begin(), options.attributes.end());
  return sequences;
}

std::string annotator() {
  const char* user = std::getenv("USER");
  return user != nullptr && *user != '\0' ? user : "unknown";
}

void run_export(const AnnotateOptions& options) {
  for (const std::string& attribute : options.attributes) check_attribute(attribute);
  const AnnotationSource source = read_annotation_source(options.source);
  const std::vector<AnnotatedSequence> sequences = sequences_of(options, source);
  export_dataset(options.out, eval::protocol_from_string(options.layout), source, sequences,
                 {annotator(), base::utc_now()});
  std::cout << "exported " << sequences.size() << " sequence" << (sequences.size() == 1 ? "" : "s")
            << " of " << options.source << " to " << options.out << " (" << options.layout
            << " layout)\n";
}

}  // namespace

void add_annotate_command(CLI::App& app) {
  auto options = std::make_shared<AnnotateOptions>();
  CLI::App* annotate = app.add_subcommand(
      "annotate", "Turn a capture session or a sequence into a benchmark dataset");
  annotate->add_option("SOURCE", options->source, "A capture session or a sequence folder")
      ->required();
  annotate->add_option("--export", options->out, "Write the dataset to this new folder")
      ->required();
  annotate->add_option("--layout", options->layout, "rgbt234, gtot or lasher")
      ->check(CLI::IsMember({"rgbt234", "gtot", "lasher"}))
      ->capture_default_str();
  annotate->add_option("--cut", options->cuts,
                       "FIRST-LAST: one sequence of these frames (1-based, inclusive); repeat "
                       "for more (default: the whole source)");
  annotate->add_option("--attribute", options->attributes,
                       "An attribute every exported sequence carries (NO PO HO LI LR TC DEF FM "
                       "SV MB CM BC); repeat for more");
  annotate->callback([options] { run_export(*options); });
}

}  // namespace rgbt::app
