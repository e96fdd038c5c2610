// `rgbt-rig annotate SOURCE --export DIR`: a session or sequence, whole or cut, exported as a
// benchmark dataset without a browser; `--listen ADDR:PORT`: the workbench that does it in one
// (docs/annotation.md).
#include <csignal>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "app/commands.h"
#include "operator/annotation/dataset_export.h"
#include "operator/annotation/workbench.h"

namespace rgbt::app {

using op::AnnotatedSequence;
using op::AnnotationSource;
using op::check_attribute;
using op::cut_sequence;
using op::export_dataset;
using op::export_record_now;
using op::named_cut;
using op::parse_cut;
using op::parse_listen;
using op::read_annotation_source;
using op::Workbench;
using op::WorkbenchSettings;

namespace {

struct AnnotateOptions {
  std::string source;
  std::string out;
  std::string layout = "rgbt234";
  std::vector<std::string> cuts;
  std::vector<std::string> attributes;
  std::string listen;
  std::string save;
  std::string export_root = ".";
  std::string token_file;
};

// A session with no cuts is one sequence, its boxes as they stand; each cut is named after its
// source and frame range.
std::vector<AnnotatedSequence> sequences_of(const AnnotateOptions& options,
                                            const AnnotationSource& source) {
  std::vector<AnnotatedSequence> sequences;
  if (options.cuts.empty())
    sequences.push_back(cut_sequence(source, 1, source.frames(), /*measure_light=*/true));
  for (const std::string& text : options.cuts) {
    const auto [first, last] = parse_cut(text);
    sequences.push_back(named_cut(source, first, last, /*measure_light=*/true));
  }
  for (AnnotatedSequence& s : sequences)
    s.attributes.insert(options.attributes.begin(), options.attributes.end());
  return sequences;
}

void run_export(const AnnotateOptions& options) {
  for (const std::string& attribute : options.attributes) check_attribute(attribute);
  const AnnotationSource source = read_annotation_source(options.source);
  const std::vector<AnnotatedSequence> sequences = sequences_of(options, source);
  export_dataset(options.out, eval::protocol_from_string(options.layout), source, sequences,
                 export_record_now());
  std::cout << "exported " << sequences.size() << " sequence" << (sequences.size() == 1 ? "" : "s")
            << " of " << options.source << " to " << options.out << " (" << options.layout
            << " layout)\n";
}

// Serves the workbench until SIGINT or SIGTERM. The signals are blocked before the server's
// threads start, so they inherit the mask and only this thread takes them.
void run_workbench(const AnnotateOptions& options) {
  WorkbenchSettings settings;
  parse_listen(options.listen, settings.http, "--listen");
  settings.http.token_file = options.token_file;
  const std::filesystem::path source = std::filesystem::path(options.source).lexically_normal();
  // Beside the source, never in it: "walk-01/" saves to walk-01.annotation.
  const std::filesystem::path named = source.has_filename() ? source : source.parent_path();
  settings.save_folder = options.save.empty()
                             ? std::filesystem::path(named.string() + ".annotation")
                             : std::filesystem::path(options.save);
  settings.export_root = options.export_root;
  sigset_t stop;
  sigemptyset(&stop);
  sigaddset(&stop, SIGINT);
  sigaddset(&stop, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop, nullptr);
  const Workbench workbench(source, settings);
  std::cout << "annotate: " << workbench.server().url()
            << " (token: " << workbench.server().token_where()
            << "; saves: " << settings.save_folder.string() << ")" << std::endl;
  int signal = 0;
  sigwait(&stop, &signal);
}

}  // namespace

void add_annotate_command(CLI::App& app) {
  auto options = std::make_shared<AnnotateOptions>();
  CLI::App* annotate = app.add_subcommand(
      "annotate", "Turn a capture session or a sequence into a benchmark dataset");
  annotate->add_option("SOURCE", options->source, "A capture session or a sequence folder")
      ->required();
  CLI::Option* out =
      annotate->add_option("--export", options->out, "Write the dataset to this new folder");
  CLI::Option* listen = annotate->add_option(
      "--listen", options->listen,
      "Serve the workbench at ADDR:PORT (127.0.0.1:8090; port 0: any free one)");
  out->excludes(listen);
  listen->excludes(out);
  annotate
      ->add_option("--save", options->save,
                   "The workbench's saves, one file a cut (default: SOURCE.annotation)")
      ->needs(listen);
  annotate
      ->add_option("--export-root", options->export_root,
                   "The folder the workbench exports datasets into")
      ->needs(listen)
      ->capture_default_str();
  annotate
      ->add_option("--token-file", options->token_file,
                   "The workbench's token: read when it exists (0600), else written there")
      ->needs(listen);
  annotate->add_option("--layout", options->layout, "rgbt234, gtot or lasher")
      ->check(CLI::IsMember({"rgbt234", "gtot", "lasher"}))
      ->capture_default_str();
  annotate->add_option("--cut", options->cuts,
                       "FIRST-LAST: one sequence of these frames (1-based, inclusive); repeat "
                       "for more (default: the whole source)");
  annotate->add_option("--attribute", options->attributes,
                       "An attribute every exported sequence carries (NO PO HO LI LR TC DEF FM "
                       "SV MB CM BC); repeat for more");
  annotate->callback([options] {
    if (!options->listen.empty()) return run_workbench(*options);
    if (options->out.empty()) throw CLI::RequiredError("--export or --listen");
    run_export(*options);
  });
}

}  // namespace rgbt::app
