// Reading YAML key by key against a table of fields, with the file and line in every error and
// unknown keys, repeated keys, non-finite numbers, values out of range and overlong lists refused:
// the rig's configuration and its calibration files.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

#include "base/range.h"

namespace rgbt::base {

// The files the configuration and calibration are read from: both are a few kilobytes
// (config/rig.yaml with every comment is under 4 KiB); the cap keeps the parser's memory bounded
// whatever file is named, a device or a FIFO included.
inline constexpr std::size_t max_yaml_file_bytes = 64 * 1024;
// No setting holds more (a calibration sweep of one position per 2° of the table's whole turn
// has 180): a longer list is a mistake, and each element costs the parser hundreds of bytes.
inline constexpr std::size_t max_yaml_list_length = 256;

// One key of a section and how to read its value.
struct Field {
  std::string key;
  std::function<void(const YAML::Node&)> read;
};

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& what) const {
    fail_on_line(node.Mark().line + 1, what);
  }
  // For checks across fields: the line of `key` ("turntable.home_angle_deg") when the file set
  // it, else that of `fallback`.
  [[noreturn]] void fail_at(const std::string& key, const YAML::Node& fallback,
                            const std::string& what) const {
    const auto line = lines_.find(key);
    if (line == lines_.end()) fail(fallback, what);
    fail_on_line(line->second, what);
  }

  // Whether the file set `key` ("cameras.thermal_mapping.low").
  bool gave(const std::string& key) const { return lines_.count(key) > 0; }

  // Reads every key of a map against its fields; a key with no field, or one given twice (which
  // yaml-cpp would let the last win silently), is an error.
  void section(const YAML::Node& node, const std::string& path, const std::vector<Field>& fields);

  template <typename T>
  std::function<void(const YAML::Node&)> value(T& out) {
    return [this, &out](const YAML::Node& node) {
      try {
        out = node.as<T>();
      } catch (const YAML::Exception&) {
        fail(node, where_ + ": \"" + (node.IsScalar() ? node.Scalar() : std::string("…")) +
                       "\" is not " + kind<T>());
      }
      check_numbers(node, out);
    };
  }

  // A number that must lie in `range`.
  template <typename T>
  std::function<void(const YAML::Node&)> value(T& out, const Range& range) {
    static_assert(std::is_arithmetic_v<T>);
    return [this, &out, range](const YAML::Node& node) {
      value(out)(node);
      if (!range.holds(static_cast<double>(out)))
        fail(node, where_ + ": " + range.refusal(node.Scalar()));
    };
  }

  const std::string& where() const { return where_; }

 private:
  [[noreturn]] void fail_on_line(int line, const std::string& what) const {
    throw std::runtime_error(file_ + ":" + std::to_string(line) + ": " + what);
  }
  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }
  template <typename T>
  static const char* kind() {
    if constexpr (std::is_same_v<T, bool>) return "true or false";
    if constexpr (std::is_integral_v<T>) return "an integer";
    if constexpr (std::is_floating_point_v<T>) return "a number";
    if constexpr (std::is_same_v<T, std::string>) return "text";
    return "a list of the right kind";
  }
  // yaml-cpp reads .nan and .inf as numbers; no setting means either.
  template <typename T>
  void check_numbers(const YAML::Node& node, const T& v) {
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(v))
        fail(node, where_ + ": \"" + node.Scalar() + "\" is not a finite number");
    } else if constexpr (requires {
                           v.size();
                           v.begin();
                         } &&
                         !std::is_same_v<T, std::string>) {
      if (v.size() > max_yaml_list_length)
        fail(node, where_ + ": a list of " + std::to_string(v.size()) + " items; at most " +
                       std::to_string(max_yaml_list_length) + " are taken");
      std::size_t i = 0;
      for (const auto& item : v) check_numbers(node[i++], item);
    }
  }

  std::string file_;
  std::string where_;
  std::map<std::string, int> lines_;  // each key read, by its path, and its line
};

// The file parsed; its text into `text` when given. Throws std::runtime_error "FILE: cannot read
// WHAT", "FILE: not a regular file", "FILE: larger than …", "FILE:LINE: parse error" or
// "FILE:LINE: a second YAML document".
YAML::Node load_yaml_file(const std::filesystem::path& file, const std::string& what,
                          std::string* text = nullptr);
// Its two halves: the file's text, with the same refusals of what cannot be read; and text
// parsed, errors naming `where` and its line.
std::string read_yaml_text(const std::filesystem::path& file, const std::string& what);
YAML::Node parse_yaml_text(const std::string& content, const std::string& where,
                           const std::string& what);

}  // namespace rgbt::base
