// Fuzz target: a rig configuration file, through the loader `run` and `config --check` use.
#include <stdexcept>

#include "app/rig_config.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path file = rgbt::fuzz::fresh_scratch_folder() / "rig.yaml";
  rgbt::fuzz::write_bytes(file, {reinterpret_cast<const char*>(data), size});
  try {
    rgbt::app::load_rig_config(file);
  } catch (const std::exception&) {
    // A refusal with a message is the loader's answer to bad input; only a crash is a finding.
  }
  return 0;
}
