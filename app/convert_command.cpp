// `rgbt-rig convert SRC DST`: an image folder into a raw frame container, or back.
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "drivers/camera/recording_conversion.h"

namespace rgbt::app {
namespace {

struct ConvertOptions {
  std::string from;
  std::string to;
  double fps = 0.0;
};

void convert(const ConvertOptions& options) {
  const drivers::ConversionSummary done =
      drivers::convert_recording(options.from, options.to, options.fps);
  std::cout << options.from << " -> " << options.to << ": " << done.frames << " frames "
            << done.layout.width << "x" << done.layout.height << " "
            << drivers::to_string(done.layout.format)
            << (done.timestamps ? ", with timestamps" : ", no timestamps") << "\n";
  if (!done.note.empty()) std::cout << "note: " << done.note << "\n";
}

}  // namespace

void add_convert_command(CLI::App& app) {
  auto options = std::make_shared<ConvertOptions>();
  CLI::App* command = app.add_subcommand(
      "convert",
      "Turn an image folder into a raw frame container (docs/raw-container.md), or a container "
      "into PNG images; the direction follows from which is a folder");
  command->add_option("SRC", options->from, "Image folder or raw container")->required();
  command->add_option("DST", options->to, "Raw container or image folder (must not exist)")
      ->required();
  command
      ->add_option("--fps", options->fps, "Nominal rate to record in a new container (0: unknown)")
      ->check(within(recorded_fps));
  command->callback([options] { convert(*options); });
}

}  // namespace rgbt::app
