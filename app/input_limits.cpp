// How a range and a refusal read in the rig's errors.
#include "app/input_limits.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "app/commands.h"

namespace rgbt::app {
namespace {

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", v);
  return text;
}

}  // namespace

std::string Range::text() const {
  return (min_open ? "(" : "[") + number(min) + ", " + number(max) + (max_open ? ")" : "]");
}

std::string Range::refusal(const std::string& value) const {
  return value + " is outside " + text() + (*why != '\0' ? std::string(" (") + why + ")" : "");
}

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
