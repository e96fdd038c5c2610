// Fuzz target: an alignment calibration file, loaded and summarised as `calibrate --json` does.
#include <stdexcept>

#include "calibration/calibration_file.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::filesystem::path file = rgbt::fuzz::fresh_scratch_folder() / "calibration.yaml";
  rgbt::fuzz::write_bytes(file, {reinterpret_cast<const char*>(data), size});
  try {
    const rgbt::calibration::Calibration loaded = rgbt::calibration::load_calibration(file);
    rgbt::calibration::calibration_json(loaded);
  } catch (const std::exception&) {
    // A refusal with a message is the loader's answer to bad input; only a crash is a finding.
  }
  return 0;
}
