// The rgbt-rig subcommands, each registered on the command line by its own file.
#pragma once

#include <CLI/CLI.hpp>

#include "app/input_limits.h"

namespace rgbt::app {

// An option's check that its number lies in `range` (app/input_limits.h), saying the range and why.
CLI::Validator within(const Range& range);
// An output file's check that its folder exists: a mistyped folder is refused before a run, not
// created (or failed on) after it.
CLI::Validator in_existing_folder();

void add_calibration_commands(CLI::App& app);
void add_camera_commands(CLI::App& app);
void add_convert_command(CLI::App& app);
void add_ctl_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_track_command(CLI::App& app);
void add_demo_command(CLI::App& app);
void add_make_sequence_command(CLI::App& app);
void add_cut_sequence_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_replay_command(CLI::App& app);
void add_session_command(CLI::App& app);
void add_annotate_command(CLI::App& app);

}  // namespace rgbt::app
