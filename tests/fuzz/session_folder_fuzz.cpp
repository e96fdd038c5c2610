// Fuzz target: a session or sequence folder built from the input (files, folders, symlinks and
// small valid images under the names the readers look for, or any other name), then listed and
// read as replay, track and eval do: the image listing, the session's complete frames, the
// sequence's ground truth and first box, its frames decoded, and the file cameras' folders.
#include <array>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <vector>

#include "base/image_folder.h"
#include "drivers/camera/recorded_frames.h"
#include "eval/dataset.h"
#include "eval/sequence_images.h"
#include "rig/session_recorder.h"
#include "tests/fuzz/fuzz_input.h"

namespace {
namespace fs = std::filesystem;

constexpr std::array<const char*, 5> folders = {"", "visible", "infrared", "v", "i"};
constexpr std::array<const char*, 14> names = {
    "00001v.png",  "00002v.png",   "00001i.png",        "00002i.png",    "timestamps.txt",
    "visible.txt", "infrared.txt", "init.txt",          "turntable.txt", "session.yaml",
    ".00003v.png", "00003v.JPG",   "groundTruth_i.txt", "tracker.txt"};

// A 4×3 image in one of the types a session or sequence holds, PNG-encoded.
std::string image_bytes(std::uint8_t kind) {
  constexpr std::array<int, 3> types = {CV_8UC3, CV_8UC1, CV_16UC1};
  const cv::Mat image(3 + kind / 3 % 2, 4, types[kind % 3], cv::Scalar::all(kind));
  std::vector<std::uint8_t> png;
  cv::imencode(".png", image, png);
  return {png.begin(), png.end()};
}

// A name from the list, or the input's own text made into one file name.
std::string entry_name(rgbt::fuzz::FuzzBytes& in) {
  const auto pick = in.take<std::uint8_t>();
  if (pick < 2 * names.size()) return names[pick % names.size()];
  std::string name = in.take_text(32);
  for (char& c : name)
    if (c == '/' || c == '\0') c = '_';
  return name.empty() || name == "." || name == ".." ? "x" : name;
}

void build(const fs::path& root, rgbt::fuzz::FuzzBytes& in) {
  for (int entries = 0; entries < 24 && !in.empty(); ++entries) {
    const auto kind = in.take<std::uint8_t>();
    const fs::path folder = root / folders[kind / 4 % folders.size()];
    const fs::path path = folder / entry_name(in);
    std::error_code ignored;
    fs::create_directories(folder, ignored);
    switch (kind % 4) {
      case 0:
        rgbt::fuzz::write_bytes(path, in.take_text(255));
        break;
      case 1:
        fs::create_directories(path, ignored);
        break;
      case 2:
        fs::create_symlink(in.take_text(32), path, ignored);
        break;
      default:
        rgbt::fuzz::write_bytes(path, image_bytes(in.take<std::uint8_t>()));
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path root = rgbt::fuzz::fresh_scratch_folder() / "session";
  fs::create_directories(root);
  rgbt::fuzz::FuzzBytes in(data, size);
  try {
    build(root, in);
  } catch (const std::exception&) {
    return 0;  // a name the file system refuses: no folder to read
  }
  for (const char* band : {"visible", "infrared"}) {
    rgbt::fuzz::refused_or_read([&] { rgbt::base::image_files_in(root / band); });
    rgbt::fuzz::refused_or_read([&] { rgbt::drivers::ImageFolderFrames frames(root / band); });
  }
  rgbt::fuzz::refused_or_read([&] { rgbt::rig::read_session(root); });
  rgbt::fuzz::refused_or_read([&] {
    rgbt::eval::Protocol protocol = rgbt::eval::Protocol::rgbt234;
    rgbt::eval::initial_box(root, rgbt::eval::load_sequence_truth(root, protocol));
  });
  rgbt::fuzz::refused_or_read([&] {
    const rgbt::eval::SequenceFiles files = rgbt::eval::find_sequence_files(root);
    for (std::size_t k = 0; k < std::min<std::size_t>(files.frames(), 2); ++k)
      rgbt::eval::decode_frame(files, k);
  });
  return 0;
}
