// `rgbt-rig session repair`: the one command that trims an interrupted capture session to its
// complete frames; no capture or reader does it on the way.
#include <iostream>
#include <memory>
#include <string>

#include "app/commands.h"
#include "rig/session_folder.h"

namespace rgbt::app {

using rig::repair_session;

void add_session_command(CLI::App& app) {
  CLI::App* session = app.add_subcommand("session", "Look after capture sessions");
  session->require_subcommand(1);
  auto folder = std::make_shared<std::string>();
  CLI::App* repair = session->add_subcommand(
      "repair",
      "Trim an interrupted session to its complete frames: lines and images past them are "
      "removed; what a crash cannot leave is refused, untouched (docs/sessions.md)");
  repair->add_option("SESSION", *folder, "The session folder")->required();
  repair->callback([folder] { std::cout << repair_session(*folder) << "\n"; });
}

}  // namespace rgbt::app
