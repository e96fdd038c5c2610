// The error every reader of input files throws: it names the file, the line and what was expected.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

namespace rgbt::base {

class InputError : public std::runtime_error {
 public:
  // `line` 0 names the file alone.
  InputError(const std::filesystem::path& file, int line, const std::string& what)
      : std::runtime_error(file.string() + (line > 0 ? ":" + std::to_string(line) : "") + ": " +
                           what) {}
};

}  // namespace rgbt::base
