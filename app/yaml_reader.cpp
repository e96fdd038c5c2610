// Loading a YAML file of bounded size with the parser's line in its errors, and reading its
// sections key by key.
#include "app/yaml_reader.h"

#include <fstream>
#include <stdexcept>

namespace rgbt::app {

void Reader::section(const YAML::Node& node, const std::string& path,
                     const std::vector<Field>& fields) {
  if (!node.IsMap()) fail(node, path + ": expected a map of keys");
  std::map<std::string, int> seen;
  for (const auto& item : node) {
    const std::string key = item.first.as<std::string>();
    const int line = item.first.Mark().line + 1;
    const auto [first, fresh] = seen.emplace(key, line);
    if (!fresh)
      fail(item.first, "key \"" + join(path, key) + "\" given twice (first on line " +
                           std::to_string(first->second) + ")");
    const Field* field = nullptr;
    for (const Field& f : fields) field = key == f.key ? &f : field;
    if (field == nullptr) {
      std::string known;
      for (const Field& f : fields) known += (known.empty() ? "" : ", ") + f.key;
      fail(item.first, "unknown key \"" + join(path, key) + "\" (known: " + known + ")");
    }
    where_ = join(path, key);
    lines_[where_] = line;
    field->read(item.second);
  }
}

YAML::Node load_yaml_file(const std::filesystem::path& file, const std::string& what,
                          std::string* text) {
  std::error_code error;
  if (!std::filesystem::exists(file, error))
    throw std::runtime_error(file.string() + ": cannot read " + what + ": no such file");
  if (!std::filesystem::is_regular_file(file, error))
    throw std::runtime_error(file.string() + ": cannot read " + what +
                             ": not a regular file (a device or a pipe has no end to stop at)");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::runtime_error(file.string() + ": cannot read " + what);
  // One byte over the cap tells a file at the cap from a longer one.
  std::string content(max_yaml_file_bytes + 1, '\0');
  in.read(content.data(), static_cast<std::streamsize>(content.size()));
  content.resize(static_cast<std::size_t>(in.gcount()));
  if (content.size() > max_yaml_file_bytes)
    throw std::runtime_error(file.string() + ": larger than " +
                             std::to_string(max_yaml_file_bytes / 1024) + " KiB: " + what +
                             " is a few kilobytes");
  if (text != nullptr) *text = content;
  try {
    const std::vector<YAML::Node> documents = YAML::LoadAll(content);
    if (documents.size() > 1)
      throw std::runtime_error(file.string() + ":" + std::to_string(documents[1].Mark().line + 1) +
                               ": a second YAML document: " + what + " is one document");
    return documents.empty() ? YAML::Node() : documents.front();
  } catch (const YAML::ParserException& e) {
    throw std::runtime_error(file.string() + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

}  // namespace rgbt::app
