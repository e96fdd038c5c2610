// Times as the project's records write them: UTC, ISO 8601, to the second.
#pragma once

#include <cstdint>
#include <string>

namespace rgbt::base {

// "2026-12-14T21:30:00Z" for seconds since the Unix epoch.
std::string utc_text(std::int64_t unix_s);
// The same for the present moment.
std::string utc_now();

}  // namespace rgbt::base
