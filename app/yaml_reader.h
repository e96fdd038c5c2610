// Reading YAML key by key against a table of fields, with the file and line in every error and
// unknown keys refused: the rig's configuration and its calibration files.
#pragma once

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace rgbt::app {

// One key of a section and how to read its value.
struct Field {
  std::string key;
  std::function<void(const YAML::Node&)> read;
};

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& what) const {
    throw std::runtime_error(file_ + ":" + std::to_string(node.Mark().line + 1) + ": " + what);
  }

  // Reads every key of a map against its fields; a key with no field is an error.
  void section(const YAML::Node& node, const std::string& path, const std::vector<Field>& fields) {
    if (!node.IsMap()) fail(node, path + ": expected a map of keys");
    for (const auto& item : node) {
      const std::string key = item.first.as<std::string>();
      const Field* field = nullptr;
      for (const Field& f : fields) field = key == f.key ? &f : field;
      if (field == nullptr) {
        std::string known;
        for (const Field& f : fields) known += (known.empty() ? "" : ", ") + f.key;
        fail(item.first, "unknown key \"" + join(path, key) + "\" (known: " + known + ")");
      }
      where_ = join(path, key);
      field->read(item.second);
    }
  }

  template <typename T>
  std::function<void(const YAML::Node&)> value(T& out) {
    return [this, &out](const YAML::Node& node) {
      try {
        out = node.as<T>();
      } catch (const YAML::Exception&) {
        fail(node, where_ + ": \"" + (node.IsScalar() ? node.Scalar() : std::string("…")) +
                       "\" is not " + kind<T>());
      }
    };
  }

  const std::string& where() const { return where_; }

 private:
  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  template <typename T>
  static const char* kind() {
    if constexpr (std::is_same_v<T, bool>) return "true or false";
    if constexpr (std::is_integral_v<T>) return "an integer";
    if constexpr (std::is_floating_point_v<T>) return "a number";
    return "text";
  }

  std::string file_;
  std::string where_;
};

// The file parsed; its text into `text` when given. Throws std::runtime_error "FILE: cannot read
// WHAT" or "FILE:LINE: parse error".
YAML::Node load_yaml_file(const std::filesystem::path& file, const std::string& what,
                          std::string* text = nullptr);

}  // namespace rgbt::app
