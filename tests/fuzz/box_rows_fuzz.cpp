// Fuzz target: a box file read as tracker results, as ground truth and as GTOT corners, and a
// sequence's ground truth and first box found by eval's readers.
#include "eval/box_file.h"
#include "eval/dataset.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace eval = rgbt::eval;
  const std::filesystem::path sequence = rgbt::fuzz::fresh_scratch_folder();
  const std::filesystem::path rows = sequence / "visible.txt";
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  rgbt::fuzz::write_bytes(rows, text);
  rgbt::fuzz::refused_or_read([&] { eval::read_result_rows(rows); });
  rgbt::fuzz::refused_or_read([&] { eval::read_boxes(rows); });
  rgbt::fuzz::refused_or_read([&] { eval::read_corner_boxes(rows); });
  rgbt::fuzz::write_bytes(sequence / "infrared.txt", text);
  rgbt::fuzz::write_bytes(sequence / "init.txt", text.substr(0, text.find('\n')));
  rgbt::fuzz::refused_or_read([&] {
    eval::Protocol protocol = eval::Protocol::rgbt234;
    eval::initial_box(sequence, eval::load_sequence_truth(sequence, protocol));
  });
  return 0;
}
