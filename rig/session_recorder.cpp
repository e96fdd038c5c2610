// Writing a capture session: slots handed over lock-free, images renamed into place, lines
// appended after them, and the session's metadata.
#include "rig/session_recorder.h"

#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <chrono>
#include <cstring>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "base/atomic_file.h"
#include "base/image_folder.h"
#include "base/image_header.h"
#include "base/input_error.h"
#include "base/json.h"
#include "base/utc_time.h"
#include "drivers/camera/recorded_frames.h"
#include "rt/monotonic_clock.h"
#include "tracker/track_state.h"

namespace rgbt::rig {
namespace fs = std::filesystem;
namespace {

// How a frame's pixels are kept, in words: "320x240 16-bit grey".
std::string frame_kind(const cv::Mat& image) {
  const char* kind = image.type() == CV_8UC3    ? "8-bit colour"
                     : image.type() == CV_16UC1 ? "16-bit grey"
                                                : "8-bit grey";
  return std::to_string(image.cols) + "x" + std::to_string(image.rows) + " " + kind;
}

// The session's first frame of a band must be kept as this run's slots keep theirs: readers take
// a band's frames as one size and type.
void check_same_frames(const fs::path& image, const cv::Mat& slot) {
  base::refuse_oversized_image(image);
  const cv::Mat first = cv::imread(image.string(), cv::IMREAD_UNCHANGED);
  if (first.empty()) throw base::InputError(image, 0, "cannot decode; nothing was written");
  if (first.size() != slot.size() || first.type() != slot.type())
    throw base::InputError(image, 0,
                           "the session's frames are " + frame_kind(first) + ", this capture's " +
                               frame_kind(slot) +
                               ": --append keeps one size and type (a new --out folder takes "
                               "these); nothing was written");
}

// A YAML mapping as one item of a block list, two spaces in.
std::string as_list_item(const std::string& mapping) {
  std::string item;
  std::size_t start = 0;
  for (std::size_t end = 0; start < mapping.size(); start = end + 1) {
    end = mapping.find('\n', start);
    if (end == std::string::npos) end = mapping.size();
    const std::string line = mapping.substr(start, end - start);
    item += (start == 0 ? "  - " : line.empty() ? "" : "    ") + line + "\n";
  }
  return item;
}

// The segments a session.yaml holds, as written. One from before segments were kept is one
// segment: its top-level keys were its only run's.
std::string segments_in(const fs::path& session_yaml) {
  std::ifstream in(session_yaml);
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const std::string marker = "\nsegments:\n";
  const std::size_t segments = text.find(marker);
  if (segments != std::string::npos) return text.substr(segments + marker.size());
  return as_list_item(text.substr(text.find('\n') + 1));
}

std::FILE* open_for_append(const fs::path& file) {
  std::FILE* f = std::fopen(file.c_str(), "a");
  if (f == nullptr)
    throw std::runtime_error(file.string() + ": cannot open for writing: " + std::strerror(errno));
  return f;
}

}  // namespace

SessionRecorder::SessionRecorder(const SessionOptions& options, const CaptureThread& visible,
                                 const CaptureThread& infrared)
    : options_(options), started_(base::utc_now()) {
  const drivers::CameraConfig& v = visible.camera().granted();
  const drivers::CameraConfig& ir = infrared.camera().granted();
  const bool counts = ir.format == drivers::PixelFormat::y16;
  for (int k = 0; k < slots; ++k) {
    Slot& s = slots_[static_cast<std::size_t>(k)];
    s.visible.create(v.height, v.width, CV_8UC3);
    s.infrared.create(infrared.frame_size(), counts ? CV_16UC1 : CV_8UC1);
    free_.push(k);
  }
  const fs::path& folder = options_.folder;
  if (options_.append && fs::exists(folder)) {
    continue_session();
  } else {
    if (folder.has_parent_path()) fs::create_directories(folder.parent_path());
    // Created here or refused: of two captures racing to one new folder, one is refused.
    if (!fs::create_directory(folder))
      throw std::runtime_error(folder.string() +
                               ": the session already exists; --append adds to it");
    lock_.emplace(folder);
  }
  fs::create_directories(folder / "visible");
  fs::create_directories(folder / "infrared");
  for (std::size_t i = 0; i < files_.size(); ++i)
    if (i != tracker_record || tracker_record_)
      files_[i] = open_for_append(folder / session_text_files[i]);
  write_metadata();
  thread_ = std::thread([this] { run(); });
}

// Every check before the first write: a refused append leaves the folder as it was.
void SessionRecorder::continue_session() {
  const fs::path& folder = options_.folder;
  if (!is_session(folder))
    throw base::InputError(folder / "session.yaml", 0,
                           "not a capture session of rgbt-rig (none, or not written by it): "
                           "--append adds only to those; nothing was written");
  lock_.emplace(folder);
  const SessionContents contents = read_session(folder);
  if (contents.interrupted())
    throw std::runtime_error(folder.string() + ": interrupted: " + contents.left_out() +
                             " lie past its " + std::to_string(contents.complete) +
                             " complete frames; `rgbt-rig session repair " + folder.string() +
                             "` removes them; nothing was written");
  if (contents.complete > 0) {
    check_same_frames(folder / "visible" / base::rgbt234_image_name(1, "v"), slots_[0].visible);
    check_same_frames(folder / "infrared" / base::rgbt234_image_name(1, "i"), slots_[0].infrared);
  }
  // A session recorded before tracker.txt goes on without it: its lines would not be its frames'.
  tracker_record_ = contents.has_tracker_record;
  next_number_ = contents.complete + 1;
  std::ifstream stamps(folder / session_text_files[0]);
  int number = 0;
  for (std::string line; std::getline(stamps, line);) {
    ++number;
    const auto [end, error] =
        std::from_chars(line.data(), line.data() + line.size(), last_stamp_ns_);
    if (error != std::errc{} || end != line.data() + line.size())
      throw base::InputError(folder / session_text_files[0], number,
                             "\"" + line + "\" is not a timestamp in nanoseconds");
  }
  earlier_segments_ = segments_in(folder / "session.yaml");
}

SessionRecorder::~SessionRecorder() { finish(); }

void SessionRecorder::on_cycle(const CycleSample& sample) {
  const CycleRecord& record = sample.record;
  if (!record.tracked || !record.paired) return;  // a session holds the tracked pairs only
  const CapturedFrame& visible = *sample.visible;
  const CapturedFrame& infrared = *sample.infrared;
  int k = -1;
  if (failed_.load(std::memory_order_acquire)) return;
  while (!free_.pop(k)) {
    if (!options_.wait_for_disk) {
      dropped_.fetch_add(1, std::memory_order_acq_rel);
      return;
    }
    rt::sleep_until_ns(rt::monotonic_ns() + 1'000'000);  // the writer frees every slot it takes
  }
  Slot& s = slots_[static_cast<std::size_t>(k)];
  visible.image.copyTo(s.visible);
  (infrared.raw16.empty() ? infrared.image : infrared.raw16).copyTo(s.infrared);
  s.visible_ns = visible.timestamp_ns;
  s.infrared_ns = infrared.timestamp_ns;
  s.box = record.box;
  s.table_deg = record.table_at_exposure_deg;
  s.confidence = record.confidence;
  s.state = record.state;
  s.visible_weight = record.visible_weight;
  s.infrared_weight = record.infrared_weight;
  ready_.push(k);
}

void SessionRecorder::append_line(std::FILE* file, const std::string& line) {
  if (std::fputs(line.c_str(), file) < 0 || std::fflush(file) != 0)
    throw std::runtime_error(std::string("cannot append a line: ") + std::strerror(errno));
}

void SessionRecorder::write(const Slot& slot) {
  const std::uint64_t n = next_number_;
  // A run appended after a reboot or on a virtual clock starts its clock again: its times are
  // shifted to follow the session's last one, so a session's timestamps never run backwards.
  if (n > 1 && written() == 0 && slot.visible_ns <= last_stamp_ns_)
    stamp_shift_ns_ = last_stamp_ns_ - std::min(slot.visible_ns, slot.infrared_ns) + 33'333'333;
  for (const auto& [folder, band, image] :
       {std::tuple{"visible", "v", &slot.visible}, std::tuple{"infrared", "i", &slot.infrared}}) {
    const fs::path final_name = options_.folder / folder / base::rgbt234_image_name(n, band);
    const fs::path temporary =
        options_.folder / folder / (".partial-" + base::rgbt234_image_name(n, band));
    errno = 0;
    if (!cv::imwrite(temporary.string(), *image)) {
      const int error = errno;
      std::error_code ignored;
      fs::remove(temporary, ignored);
      throw std::runtime_error(final_name.string() + ": cannot write: " +
                               (error != 0 ? std::strerror(error) : "the encoder failed"));
    }
    fs::rename(temporary, final_name);
  }
  char box[128];
  std::snprintf(box, sizeof box, "%.2f,%.2f,%.2f,%.2f\n", slot.box.x, slot.box.y, slot.box.w,
                slot.box.h);
  char angle[32];
  std::snprintf(angle, sizeof angle, "%.4f\n", slot.table_deg);
  // In session_text_files' order.
  append_line(files_[0], std::to_string(slot.visible_ns + stamp_shift_ns_) + "\n");
  append_line(files_[1], std::to_string(slot.infrared_ns + stamp_shift_ns_) + "\n");
  append_line(files_[2], angle);
  append_line(files_[3], box);
  append_line(files_[4], box);
  if (tracker_record_) {
    char tracker[128];
    std::snprintf(tracker, sizeof tracker, "%.4f,%.4f,%.4f,%s\n", slot.confidence,
                  slot.visible_weight, slot.infrared_weight, track_state_name(slot.state));
    append_line(files_[tracker_record], tracker);
  }
  if (options_.fsync_every > 0 && n % static_cast<std::uint64_t>(options_.fsync_every) == 0) {
    for (std::FILE* f : files_)
      if (f != nullptr) ::fsync(::fileno(f));
  }
  ++next_number_;
  written_.fetch_add(1, std::memory_order_acq_rel);
}

void SessionRecorder::run() {
  int k = -1;
  while (true) {
    if (!ready_.pop(k)) {
      if (!running_.load(std::memory_order_acquire)) return;
      rt::sleep_until_ns(rt::monotonic_ns() + 2'000'000);
      continue;
    }
    if (!failed_.load(std::memory_order_acquire)) {
      try {
        write(slots_[static_cast<std::size_t>(k)]);
      } catch (const std::exception& error) {
        failure_ = error.what();  // read by others only after failed_ is seen
        failed_.store(true, std::memory_order_release);
      }
    }
    free_.push(k);
  }
}

std::string SessionRecorder::failure() const {
  return failed_.load(std::memory_order_acquire) ? failure_ : std::string();
}

void SessionRecorder::write_metadata() {
  std::string segment = "started: " + started_ + "\n";
  segment += "software_version: " RGBT_VERSION "\n";
  segment += "first_frame: " + std::to_string(next_number_ - written()) + "\n";
  segment += "frames: " + std::to_string(written()) + "\n";
  segment += "dropped_by_recorder: " + std::to_string(dropped()) + "\n";
  if (failed_.load()) segment += "recording_stopped: " + base::json_string(failure_) + "\n";
  segment += options_.calibration;
  segment += "configuration: |\n";
  for (std::size_t start = 0; start < options_.configuration.size();) {
    const std::size_t end = options_.configuration.find('\n', start);
    segment += "  " + options_.configuration.substr(start, end - start) + "\n";
    start = end == std::string::npos ? options_.configuration.size() : end + 1;
  }
  std::string yaml = std::string(session_yaml_header) + "\n";
  yaml += "frames: " + std::to_string(next_number_ - 1) + "\n";
  yaml += "visible_frames: " + frame_kind(slots_[0].visible) + "\n";
  yaml += "infrared_frames: " + frame_kind(slots_[0].infrared) + "\n";
  yaml += "annotations: tracker output, first stage, not reviewed (visible.txt, infrared.txt)\n";
  yaml += "segments:\n" + earlier_segments_ + as_list_item(segment);
  base::write_file_atomically(options_.folder / "session.yaml", yaml);
}

void SessionRecorder::finish() {
  if (!thread_.joinable()) return;
  running_.store(false, std::memory_order_release);
  thread_.join();
  for (std::FILE* f : files_) {
    if (f == nullptr) continue;
    ::fsync(::fileno(f));
    std::fclose(f);
  }
  write_metadata();
}

}  // namespace rgbt::rig
