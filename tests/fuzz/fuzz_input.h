// What the fuzz targets share: the libFuzzer entry point, the fuzzer's bytes taken field by
// field, and a scratch folder of this process for the files a parser reads.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <exception>
#include <filesystem>
#include <string>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace rgbt::fuzz {

// Takes fixed-size fields from the front of the input; past its end every field reads as zero,
// so any input, however short, is a whole case.
class FuzzBytes {
 public:
  FuzzBytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  template <typename T>
  T take() {
    T value{};
    const std::size_t n = std::min(sizeof(T), size_);
    std::memcpy(&value, data_, n);
    data_ += n;
    size_ -= n;
    return value;
  }
  // Up to `limit` bytes, as many as the next byte says.
  std::string take_text(std::size_t limit) {
    const std::size_t n = std::min<std::size_t>({take<std::uint8_t>(), limit, size_});
    std::string text(reinterpret_cast<const char*>(data_), n);
    data_ += n;
    size_ -= n;
    return text;
  }
  std::string_view rest() const { return {reinterpret_cast<const char*>(data_), size_}; }
  bool empty() const { return size_ == 0; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
};

// A folder of this process's own under the temporary directory, emptied on every call.
std::filesystem::path fresh_scratch_folder();

// Writes `bytes` to `file`, replacing it.
void write_bytes(const std::filesystem::path& file, std::string_view bytes);

// Runs one read of fuzzed input: a refusal with a message is the reader's answer to bad input;
// only a crash or a sanitizer report is a finding.
template <typename Read>
void refused_or_read(Read read) {
  try {
    read();
  } catch (const std::exception&) {
  }
}

}  // namespace rgbt::fuzz
