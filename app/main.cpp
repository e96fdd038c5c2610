// The rgbt-rig executable: parses the command line and runs one subcommand.
#include <exception>
#include <filesystem>
#include <iostream>

#include "app/commands.h"

int main(int argc, char** argv) {
  CLI::App app{"rgbt-rig: RGB-thermal tracking rig, tracker and benchmark toolkit"};
  app.set_version_flag("--version", RGBT_VERSION);
  app.require_subcommand(1);
  rgbt::app::add_run_command(app);
  rgbt::app::add_replay_command(app);
  rgbt::app::add_demo_command(app);
  rgbt::app::add_track_command(app);
  rgbt::app::add_eval_command(app);
  rgbt::app::add_make_sequence_command(app);
  rgbt::app::add_cut_sequence_command(app);
  rgbt::app::add_camera_commands(app);
  rgbt::app::add_calibration_commands(app);
  rgbt::app::add_convert_command(app);
  rgbt::app::add_session_command(app);
  rgbt::app::add_ctl_command(app);
  rgbt::app::add_annotate_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    return app.exit(error);
  } catch (const std::filesystem::filesystem_error& error) {
    // The library's own text ("filesystem error: status: …") buries the path the user gave.
    std::cerr << "rgbt-rig: " << error.path1().string() << ": " << error.code().message() << "\n";
    return 1;
  } catch (const std::exception& error) {
    std::cerr << "rgbt-rig: " << error.what() << "\n";
    return 1;
  }
  return 0;
}
