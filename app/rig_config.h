// The rig's configuration: which rig (the simulated one, or hardware), the loop, the cameras,
// the GPIO lines, the turntable's mechanics, the servo and the simulation, read from YAML with
// errors that name the file, line and key; unknown keys are errors.
#pragma once

#include <filesystem>
#include <string>

#include "operator/console/console_settings.h"
#include "rig/rig_settings.h"

namespace rgbt::app {

// The rig's settings and the console's, as one file sets them.
struct RigConfig : rig::RigSettings {
  op::ConsoleSettings console;
};

// Throws std::runtime_error "FILE:LINE: key: what is wrong" for malformed YAML, an unknown key,
// a value of the wrong type, or mechanics the turntable refuses.
RigConfig load_rig_config(const std::filesystem::path& file);
// The same from text read elsewhere (a session's recorded configuration); `where` names it in
// every error, as the file's name does.
RigConfig parse_rig_config(const std::string& text, const std::string& where);
// The defaults, as `rgbt-rig run` uses them with no --config.
RigConfig default_rig_config();

}  // namespace rgbt::app
