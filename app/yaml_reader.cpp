// Loading a YAML file with the parser's line in its errors.
#include "app/yaml_reader.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace rgbt::app {

YAML::Node load_yaml_file(const std::filesystem::path& file, const std::string& what,
                          std::string* text) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot read " + what);
  std::stringstream content;
  content << in.rdbuf();
  if (text != nullptr) *text = content.str();
  try {
    return YAML::Load(content.str());
  } catch (const YAML::ParserException& e) {
    throw std::runtime_error(file.string() + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

}  // namespace rgbt::app
