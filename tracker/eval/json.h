// The few JSON pieces the reports need: escaped strings and numbers that round-trip (NaN as null).
#pragma once

#include <string>
#include <string_view>

namespace rgbt::eval {

std::string json_string(std::string_view text);
std::string json_number(double value);

}  // namespace rgbt::eval
