// The commands' option checks against the rig's input limits.
#include "app/input_limits.h"

#include <cstdlib>
#include <filesystem>

#include "app/commands.h"

namespace rgbt::app {

CLI::Validator within(const Range& range) {
  return CLI::Validator(
      [range](std::string& text) {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (end == text.c_str() || *end != '\0') return std::string();  // CLI11 names the type
        return range.holds(v) ? std::string() : range.refusal(text);
      },
      range.text());
}

CLI::Validator in_existing_folder() {
  return CLI::Validator(
      [](std::string& text) {
        const std::filesystem::path folder = std::filesystem::path(text).parent_path();
        return folder.empty() || std::filesystem::is_directory(folder)
                   ? std::string()
                   : "the folder " + folder.string() + " does not exist";
      },
      "FILE");
}

}  // namespace rgbt::app
