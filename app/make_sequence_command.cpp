// `rgbt-rig make-sequence` and `cut-sequence`: write a generated RGB-T sequence with ground truth,
// or a long-term one cut out of a benchmark sequence (RGBT234 layout).
#include <iostream>
#include <memory>
#include <string>

#include "app/commands.h"
#include "eval/long_term_cut.h"
#include "eval/synthetic_sequence.h"

namespace rgbt::app {
namespace {

struct MakeSequenceOptions {
  std::string out;
  eval::SyntheticSequenceSpec spec;
};

struct CutSequenceOptions {
  std::string source;
  std::string out;
  std::string kind;
  int first = 0;  // 1-based, as the user counts frames
  int frames = 30;
};

}  // namespace

void add_make_sequence_command(CLI::App& app) {
  auto options = std::make_shared<MakeSequenceOptions>();
  CLI::App* make = app.add_subcommand(
      "make-sequence", "Write a generated RGB-T sequence with known boxes in the RGBT234 layout");
  make->add_option("--out", options->out, "Sequence folder to write")->required();
  make->add_option("--frames", options->spec.frames, "Frames")
      ->capture_default_str()
      ->check(within(sequence_frames));
  make->add_option("--width", options->spec.width, "Image width")
      ->capture_default_str()
      ->check(within(frame_side_px));
  make->add_option("--height", options->spec.height, "Image height")
      ->capture_default_str()
      ->check(within(frame_side_px));
  make->add_option("--seed", options->spec.seed, "Varies the scene and the noise")
      ->capture_default_str();
  make->add_option("--infrared-dx", options->spec.infrared_dx, "Thermal offset, pixels right")
      ->capture_default_str();
  make->add_option("--infrared-dy", options->spec.infrared_dy, "Thermal offset, pixels down")
      ->capture_default_str();
  make->add_option("--zoom", options->spec.zoom,
                   "Per frame, the target's size is multiplied by this (1.01: grows 1%/frame)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  make->callback([options] {
    eval::write_synthetic_sequence(options->out, options->spec);
    std::cout << "wrote " << options->spec.frames << " frame pairs to " << options->out << "\n";
  });
}

void add_cut_sequence_command(CLI::App& app) {
  auto options = std::make_shared<CutSequenceOptions>();
  CLI::App* cut = app.add_subcommand(
      "cut-sequence",
      "Write a long-term sequence cut out of a benchmark one: the target hidden for a while, with "
      "the truth absent (0,0,0,0) while it is");
  cut->add_option("--sequence", options->source, "Sequence folder to cut (RGBT234 layout)")
      ->required()
      ->check(CLI::ExistingDirectory);
  cut->add_option("--out", options->out, "Sequence folder to write")->required();
  cut->add_option(
         "--cut", options->kind,
         "occlusion: the target covered by the background beside it; exit: a view of 0.4 of "
         "the frame each way follows it, pans away until it is out and comes back")
      ->required()
      ->check(CLI::IsMember({"occlusion", "exit"}));
  cut->add_option("--from", options->first, "First frame the target is hidden (1-based)")
      ->required()
      ->check(within(sequence_frames));
  cut->add_option("--frames", options->frames, "Frames it stays hidden")
      ->capture_default_str()
      ->check(within(sequence_frames));
  cut->callback([options] {
    const eval::LongTermCut spec{
        options->kind == "exit" ? eval::CutKind::exit : eval::CutKind::occlusion,
        options->first - 1, options->frames};
    eval::write_long_term_cut(options->source, options->out, spec);
    std::cout << "wrote " << options->out << ": the target hidden from frame " << options->first
              << " for " << options->frames << " frames (" << options->kind << ")\n";
  });
}

}  // namespace rgbt::app
