// A fuzz target as a plain program (no libFuzzer): runs its entry point once on each file named,
// or each file inside each folder named, so the ordinary build replays corpora and crash inputs.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include "tests/fuzz/fuzz_input.h"

namespace {
namespace fs = std::filesystem;

void replay(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)),
                                std::istreambuf_iterator<char>());
  LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
}

}  // namespace

int main(int argc, char** argv) {
  std::size_t inputs = 0;
  for (int i = 1; i < argc; ++i) {
    const fs::path path = argv[i];
    if (!fs::exists(path)) continue;  // a target with no crash found has no crashes folder
    std::vector<fs::path> files;
    if (fs::is_directory(path)) {
      for (const fs::directory_entry& entry : fs::directory_iterator(path))
        if (entry.is_regular_file()) files.push_back(entry.path());
    } else {
      files.push_back(path);
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& file : files) {
      replay(file);
      ++inputs;
    }
  }
  std::cout << inputs << " inputs replayed without a crash\n";
  if (inputs == 0) std::cerr << "no inputs: a corpus folder named is missing or empty\n";
  return inputs > 0 ? 0 : 1;
}
