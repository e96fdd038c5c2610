// Loading a YAML file of bounded size with the parser's line in its errors, and reading its
// sections key by key.
#include "base/yaml_reader.h"

#include <algorithm>
#include <fstream>
#include <stdexcept>
#include <string_view>

namespace rgbt::base {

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

namespace {

// A document marker: `---` or `...` at the start of a line, alone or before a space.
bool is_marker(std::string_view line, std::string_view marker) {
  return line.substr(0, 3) == marker &&
         (line.size() == 3 || line[3] == ' ' || line[3] == '\t' || line[3] == '\r');
}

// Whether a line holds anything beyond blanks and a comment.
bool has_content(std::string_view line) {
  const std::size_t first = line.find_first_not_of(" \t\r");
  return first != std::string_view::npos && line[first] != '#';
}

// The line where content of a second document starts, 0 for none. Found in the text rather than
// by yaml-cpp 0.7's LoadAll, which never returns on some malformed input (a fuzzed case is
// tests/fuzz/crashes/rig_config/timeout-loadall).
int second_document_line(std::string_view text) {
  bool content = false;    // the first document has begun
  bool separated = false;  // a marker closed it
  int number = 0;
  for (std::size_t start = 0; start < text.size(); ++number) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string_view line = text.substr(start, end - start);
    start = end + 1;
    if (is_marker(line, "---") || is_marker(line, "...")) {
      separated = content || line[0] == '.';
      if (separated && has_content(line.substr(3))) return number + 1;
      continue;
    }
    if (!has_content(line)) continue;
    if (separated) return number + 1;
    content = true;
  }
  return 0;
}

}  // namespace

std::string read_yaml_text(const std::filesystem::path& file, const std::string& what) {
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
  return content;
}

YAML::Node parse_yaml_text(const std::string& content, const std::string& where,
                           const std::string& what) {
  if (const int line = second_document_line(content); line > 0)
    throw std::runtime_error(where + ":" + std::to_string(line) +
                             ": a second YAML document: " + what + " is one document");
  try {
    return YAML::Load(content);
  } catch (const YAML::ParserException& e) {
    throw std::runtime_error(where + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
}

YAML::Node load_yaml_file(const std::filesystem::path& file, const std::string& what,
                          std::string* text) {
  const std::string content = read_yaml_text(file, what);
  if (text != nullptr) *text = content;
  return parse_yaml_text(content, file.string(), what);
}

}  // namespace rgbt::base
