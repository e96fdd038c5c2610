// JSON in and out through nlohmann-json: the pieces the commands' writers compose, and a reader
// whose errors name the file, the line and the column.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace rgbt::base {

// `text` as a JSON string, quoted and escaped by nlohmann-json.
std::string json_string(std::string_view text);
// The shortest text that reads back as `value` (integral values without a fraction); NaN and
// the infinities as null.
std::string json_number(double value);

// Parses `text`, read from `source` (a file name, or a request's name), and throws InputError
// naming the source, the line and the column of the first error.
nlohmann::json parse_json(std::string_view text, const std::filesystem::path& source);
// Reads and parses `file`; InputError when it cannot be read or parsed.
nlohmann::json read_json(const std::filesystem::path& file);

}  // namespace rgbt::base
