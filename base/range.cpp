// How a range and a refusal read in the rig's errors.
#include "base/range.h"

#include <cstdio>

namespace rgbt::base {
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

}  // namespace rgbt::base
