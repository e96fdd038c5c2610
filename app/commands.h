// The rgbt-rig subcommands, each registered on the command line by its own file.
#pragma once

#include <CLI/CLI.hpp>

namespace rgbt::app {

void add_calibration_commands(CLI::App& app);
void add_camera_commands(CLI::App& app);
void add_convert_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_track_command(CLI::App& app);
void add_demo_command(CLI::App& app);
void add_make_sequence_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_replay_command(CLI::App& app);
void add_session_command(CLI::App& app);

}  // namespace rgbt::app
