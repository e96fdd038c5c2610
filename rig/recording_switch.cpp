// Starting and stopping capture sessions from the console while the loop keeps running.
#include "rig/recording_switch.h"

#include <stdexcept>
#include <thread>

#include "base/folder_name.h"

namespace rgbt::rig {
namespace {

// Below this a session would fill the disk within seconds (a 640×480 pair is about 1 MB of PNG,
// 30 a second): refused at the start rather than stopped by the first failed write.
constexpr std::uintmax_t min_free_bytes = 256ull << 20;

}  // namespace

RecordingSwitch::RecordingSwitch(const CaptureThread& visible, const CaptureThread& infrared,
                                 SessionOptions session, std::filesystem::path root)
    : visible_(visible),
      infrared_(infrared),
      session_(std::move(session)),
      root_(std::move(root)) {}

RecordingSwitch::~RecordingSwitch() {
  if (std::unique_ptr<SessionRecorder> recorder = take_recorder()) recorder->finish();
}

void RecordingSwitch::on_cycle(const CycleSample& sample) {
  // Counted before the pointer is read: stop() sees the hand-over under way, or this sees nullptr.
  offering_.fetch_add(1);
  if (SessionRecorder* recorder = current_.load()) recorder->on_cycle(sample);
  offering_.fetch_sub(1);
}

nlohmann::json RecordingSwitch::start(const std::string& name) {
  base::check_folder_name(name, "session");
  const std::lock_guard<std::mutex> lock(control_);
  if (recorder_) throw std::runtime_error("a session is being recorded already: " + name_);
  std::filesystem::create_directories(root_);
  const std::uintmax_t free = std::filesystem::space(root_).available;
  if (free < min_free_bytes)
    throw std::runtime_error(root_.string() + ": " + std::to_string(free >> 20) +
                             " MiB free; a session needs at least " +
                             std::to_string(min_free_bytes >> 20));
  SessionOptions options = session_;
  options.folder = root_ / name;
  recorder_ = std::make_unique<SessionRecorder>(options, visible_, infrared_);
  name_ = name;
  current_.store(recorder_.get());
  return counts(recorder_.get());
}

std::unique_ptr<SessionRecorder> RecordingSwitch::take_recorder() {
  current_.store(nullptr);
  while (offering_.load() != 0) std::this_thread::yield();  // an offer is a copy: microseconds
  return std::move(recorder_);
}

nlohmann::json RecordingSwitch::stop() {
  const std::lock_guard<std::mutex> lock(control_);
  if (!recorder_) throw std::runtime_error("no session is being recorded");
  const std::unique_ptr<SessionRecorder> recorder = take_recorder();
  recorder->finish();  // what was offered written out, then the metadata
  nlohmann::json done = counts(recorder.get());
  done["active"] = false;
  return done;
}

nlohmann::json RecordingSwitch::counts(const SessionRecorder* recorder) const {
  nlohmann::json c = {{"active", recorder != nullptr}, {"name", name_}};
  if (recorder != nullptr) {
    c["folder"] = (root_ / name_).string();
    c["written"] = recorder->written();
    c["dropped"] = recorder->dropped();
    c["failure"] = recorder->failure();
  }
  std::error_code no_root;  // before the first session the root may not exist yet
  c["disk_free_bytes"] = std::filesystem::space(root_, no_root).available;
  return c;
}

nlohmann::json RecordingSwitch::json() const {
  const std::lock_guard<std::mutex> lock(control_);
  return counts(recorder_.get());
}

}  // namespace rgbt::rig
