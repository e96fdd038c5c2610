// The console's recording control: a capture session started and stopped while the loop runs.
// The switch stays on the loop as its pair tap and hands each tracked pair to the session in
// progress, if any; stopping one waits for an offer under way to end, never the loop for it.
#pragma once

#include <atomic>
#include <filesystem>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>

#include "app/session_recorder.h"

namespace rgbt::app {

class RecordingSwitch final : public PairTap {
 public:
  // Sessions go to `root`/NAME with `session`'s configuration and calibration text.
  RecordingSwitch(const CaptureThread& visible, const CaptureThread& infrared,
                  SessionOptions session, std::filesystem::path root);
  ~RecordingSwitch() override;

  // Loop side: the pair to the session in progress; nothing when none is.
  void offer(const CapturedFrame& visible, const CapturedFrame& infrared,
             const CycleRecord& record) override;

  // Console side. start throws std::invalid_argument for a bad name (naming it) and
  // std::runtime_error when it cannot start (one in progress, the folder there, the disk full).
  nlohmann::json start(const std::string& name);
  // The session finished and closed, with its counts; std::runtime_error when none is under way.
  nlohmann::json stop();
  // {"active","name","disk_free_bytes"}, and while recording "folder","written","dropped","failure"
  nlohmann::json json() const;

 private:
  nlohmann::json counts(const SessionRecorder* recorder) const;
  std::unique_ptr<SessionRecorder> take_recorder();

  const CaptureThread& visible_;
  const CaptureThread& infrared_;
  SessionOptions session_;
  std::filesystem::path root_;
  mutable std::mutex control_;  // the console's threads among themselves; never the loop
  std::unique_ptr<SessionRecorder> recorder_;
  std::string name_;
  std::atomic<SessionRecorder*> current_{nullptr};
  std::atomic<int> offering_{0};
};

}  // namespace rgbt::app
