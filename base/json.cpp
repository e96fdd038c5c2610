// Strings escaped by nlohmann-json, numbers by std::to_chars, and parsing with located errors.
#include "base/json.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "base/input_error.h"

namespace rgbt::base {

std::string json_string(std::string_view text) {
  // A file name may hold any bytes: invalid UTF-8 becomes U+FFFD rather than an exception that
  // would lose the whole report.
  return nlohmann::json(text).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::string json_number(double value) {
  // Not nlohmann's dump: it writes integral doubles as "1.0", and its Grisu2 gives 17 digits for
  // some values that 16 round-trip. std::to_chars gives the shortest round-trip text, which the
  // reports have always carried.
  if (!std::isfinite(value)) return "null";
  std::array<char, 32> text{};
  const auto result = std::to_chars(text.data(), text.data() + text.size(), value);
  return std::string(text.data(), result.ptr);
}

nlohmann::json parse_json(std::string_view text, const std::filesystem::path& source) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& error) {
    // error.byte is 1-based and may point one past the end, at an unexpected end of input.
    const std::size_t at = std::min<std::size_t>(error.byte > 0 ? error.byte - 1 : 0, text.size());
    const std::string_view before = text.substr(0, at);
    const auto line = static_cast<int>(std::count(before.begin(), before.end(), '\n')) + 1;
    const std::size_t line_start = before.rfind('\n');
    const std::size_t column = at - (line_start == std::string_view::npos ? 0 : line_start + 1) + 1;
    // nlohmann's message repeats its own position after "column N: "; keep only the reason.
    std::string reason = error.what();
    const std::size_t column_text = reason.find("column ");
    if (column_text != std::string::npos) {
      const std::size_t colon = reason.find(": ", column_text);
      if (colon != std::string::npos) reason = reason.substr(colon + 2);
    }
    throw InputError(source, line,
                     "column " + std::to_string(column) + ": invalid JSON: " + reason);
  }
}

nlohmann::json read_json(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file, 0, "cannot open");
  std::ostringstream content;
  content << in.rdbuf();
  return parse_json(content.str(), file);
}

}  // namespace rgbt::base
