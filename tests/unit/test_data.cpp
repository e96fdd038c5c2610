// Locates the shared data folder configured at build time and makes per-test scratch folders.
#include "tests/unit/test_data.h"

#include <gtest/gtest.h>
#include <unistd.h>

namespace rgbt::test {

std::optional<std::filesystem::path> shared_data(const std::string& relative) {
  const std::filesystem::path path = std::filesystem::path(RGBT_SHARED_DATA) / relative;
  if (!std::filesystem::exists(path)) return std::nullopt;
  return path;
}

std::filesystem::path scratch_folder() {
  const testing::TestInfo* test = testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path folder = std::filesystem::temp_directory_path() /
                                       ("rgbt-test-" + std::to_string(::getpid())) /
                                       (std::string(test->test_suite_name()) + "." + test->name());
  // Emptied on the test's first call only, so one test can make several files in it.
  static std::filesystem::path prepared;
  if (folder != prepared) {
    std::filesystem::remove_all(folder);
    std::filesystem::create_directories(folder);
    prepared = folder;
  }
  return folder;
}

}  // namespace rgbt::test
