// Where the tests find the shared real data, and scratch folders they write into.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace rgbt::test {

// ../shared/data/<relative> beside the project, or nothing when this checkout has no shared data.
std::optional<std::filesystem::path> shared_data(const std::string& relative);

// A folder under the system's temporary directory named after the running test, empty when the
// test first asks for it.
std::filesystem::path scratch_folder();

}  // namespace rgbt::test

// Skips the running test, saying which data is absent.
#define RGBT_REQUIRE_SHARED_DATA(var, relative)                                                 \
  const auto var##_found = ::rgbt::test::shared_data(relative);                                 \
  if (!var##_found) GTEST_SKIP() << "shared data " << (relative) << " is not in this checkout"; \
  const std::filesystem::path var = *var##_found
