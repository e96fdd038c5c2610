// `rgbt-rig make-sequence`: writes a generated RGB-T sequence with ground truth (RGBT234 layout).
#include <iostream>
#include <memory>
#include <string>

#include "app/commands.h"
#include "eval/synthetic_sequence.h"

namespace rgbt::app {
namespace {

struct MakeSequenceOptions {
  std::string out;
  eval::SyntheticSequenceSpec spec;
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

}  // namespace rgbt::app
