// The fuzz targets' scratch folder and file writing.
#include "tests/fuzz/fuzz_input.h"

#include <unistd.h>

#include <fstream>
#include <stdexcept>

namespace rgbt::fuzz {
namespace fs = std::filesystem;

fs::path fresh_scratch_folder() {
  static const fs::path folder =
      fs::temp_directory_path() / ("rgbt-fuzz-" + std::to_string(::getpid()));
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

void write_bytes(const fs::path& file, std::string_view bytes) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out.flush()) throw std::runtime_error(file.string() + ": cannot write the fuzz input");
}

}  // namespace rgbt::fuzz
