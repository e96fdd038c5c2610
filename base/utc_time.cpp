// Formats UTC times for session.yaml, calibration files and annotation records.
#include "base/utc_time.h"

#include <chrono>
#include <ctime>

namespace rgbt::base {

std::string utc_text(std::int64_t unix_s) {
  const auto t = static_cast<std::time_t>(unix_s);
  std::tm utc{};
  gmtime_r(&t, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return text;
}

std::string utc_now() {
  return utc_text(std::chrono::system_clock::to_time_t(std::chrono::system_clock::now()));
}

}  // namespace rgbt::base
