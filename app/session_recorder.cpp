// Writing a capture session: slots handed over lock-free, images renamed into place, lines
// appended after them, and the session's metadata.
#include "app/session_recorder.h"

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "base/atomic_file.h"
#include "drivers/camera/recorded_frames.h"
#include "rt/monotonic_clock.h"

namespace rgbt::app {
namespace fs = std::filesystem;
namespace {

constexpr const char* text_files[] = {"visible/timestamps.txt", "infrared/timestamps.txt",
                                      "turntable.txt", "visible.txt", "infrared.txt"};

std::size_t lines_in(const fs::path& file) {
  std::ifstream in(file);
  std::size_t lines = 0;
  for (std::string line; std::getline(in, line);) lines += line.empty() ? 0 : 1;
  return lines;
}

// Keeps the first `lines` lines of a file: what an interrupted session's complete frames own.
void keep_lines(const fs::path& file, std::size_t lines) {
  std::ifstream in(file);
  std::string kept;
  std::string line;
  for (std::size_t k = 0; k < lines && std::getline(in, line); ++k) kept += line + "\n";
  in.close();
  base::write_file_atomically(file, kept);
}

std::string utc_now() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return text;
}

std::FILE* open_for_append(const fs::path& file) {
  std::FILE* f = std::fopen(file.c_str(), "a");
  if (f == nullptr)
    throw std::runtime_error(file.string() + ": cannot open for writing: " + std::strerror(errno));
  return f;
}

}  // namespace

std::size_t complete_frames(const fs::path& session) {
  std::size_t frames = lines_in(session / text_files[0]);
  for (const char* name : text_files) frames = std::min(frames, lines_in(session / name));
  for (std::size_t k = 1; k <= frames; ++k) {
    for (const auto& [folder, band] : {std::pair{"visible", "v"}, std::pair{"infrared", "i"}}) {
      const fs::path image = session / folder / drivers::rgbt234_image_name(k, band);
      if (!fs::exists(image))
        throw std::runtime_error(image.string() + ": missing, though frame " + std::to_string(k) +
                                 " has its lines");
    }
  }
  return frames;
}

SessionRecorder::SessionRecorder(const SessionOptions& options, const CaptureThread& visible,
                                 const CaptureThread& infrared)
    : options_(options), started_(utc_now()) {
  const fs::path& folder = options_.folder;
  if (fs::exists(folder) && !options_.append)
    throw std::runtime_error(folder.string() + ": the session already exists; --append adds to it");
  if (options_.append && fs::exists(folder)) {
    const std::size_t frames = complete_frames(folder);
    for (const char* name : text_files) keep_lines(folder / name, frames);
    next_number_ = frames + 1;
    std::ifstream stamps(folder / text_files[0]);
    for (std::string line; std::getline(stamps, line);)
      if (!line.empty()) last_stamp_ns_ = std::stoll(line);
  }
  fs::create_directories(folder / "visible");
  fs::create_directories(folder / "infrared");
  visible_stamps_ = open_for_append(folder / text_files[0]);
  infrared_stamps_ = open_for_append(folder / text_files[1]);
  angles_ = open_for_append(folder / text_files[2]);
  visible_boxes_ = open_for_append(folder / text_files[3]);
  infrared_boxes_ = open_for_append(folder / text_files[4]);
  const drivers::CameraConfig& v = visible.camera().granted();
  const drivers::CameraConfig& ir = infrared.camera().granted();
  const bool counts = ir.format == drivers::PixelFormat::y16;
  for (int k = 0; k < slots; ++k) {
    Slot& s = slots_[static_cast<std::size_t>(k)];
    s.visible.create(v.height, v.width, CV_8UC3);
    s.infrared.create(ir.height, ir.width, counts ? CV_16UC1 : CV_8UC1);
    free_.push(k);
  }
  write_metadata();
  thread_ = std::thread([this] { run(); });
}

SessionRecorder::~SessionRecorder() { finish(); }

void SessionRecorder::offer(const CapturedFrame& visible, const CapturedFrame& infrared,
                            const CycleRecord& record) {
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
    const fs::path final_name = options_.folder / folder / drivers::rgbt234_image_name(n, band);
    const fs::path temporary =
        options_.folder / folder / (".partial-" + drivers::rgbt234_image_name(n, band));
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
  append_line(visible_stamps_, std::to_string(slot.visible_ns + stamp_shift_ns_) + "\n");
  append_line(infrared_stamps_, std::to_string(slot.infrared_ns + stamp_shift_ns_) + "\n");
  char angle[32];
  std::snprintf(angle, sizeof angle, "%.4f\n", slot.table_deg);
  append_line(angles_, angle);
  append_line(visible_boxes_, box);
  append_line(infrared_boxes_, box);
  if (options_.fsync_every > 0 && n % static_cast<std::uint64_t>(options_.fsync_every) == 0) {
    for (std::FILE* f :
         {visible_stamps_, infrared_stamps_, angles_, visible_boxes_, infrared_boxes_})
      ::fsync(::fileno(f));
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
  std::string yaml = "# rgbt-rig capture session (RGBT234 layout; docs/sessions.md)\n";
  yaml += "software_version: " RGBT_VERSION "\n";
  yaml += "started: " + started_ + "\n";
  yaml += "frames: " + std::to_string(next_number_ - 1) + "\n";
  yaml += "dropped_by_recorder: " + std::to_string(dropped()) + "\n";
  yaml += "annotations: tracker output, first stage, not reviewed (visible.txt, infrared.txt)\n";
  if (failed_.load()) yaml += "recording_stopped: \"" + failure_ + "\"\n";
  yaml += options_.calibration;
  yaml += "configuration: |\n";
  std::string line;
  for (std::size_t start = 0; start < options_.configuration.size();) {
    const std::size_t end = options_.configuration.find('\n', start);
    line = options_.configuration.substr(start, end == std::string::npos ? end : end - start);
    yaml += "  " + line + "\n";
    start = end == std::string::npos ? options_.configuration.size() : end + 1;
  }
  base::write_file_atomically(options_.folder / "session.yaml", yaml);
}

void SessionRecorder::finish() {
  if (!thread_.joinable()) return;
  running_.store(false, std::memory_order_release);
  thread_.join();
  for (std::FILE* f :
       {visible_stamps_, infrared_stamps_, angles_, visible_boxes_, infrared_boxes_}) {
    ::fsync(::fileno(f));
    std::fclose(f);
  }
  write_metadata();
}

}  // namespace rgbt::app
