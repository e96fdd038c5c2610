// The console's recording control: a capture session started and stopped while the loop runs.
// The switch stays subscribed to the loop's cycles and hands each to the session in progress, if
// any; stopping one waits for a hand-over under way to end, never the loop for it.
#pragma once

#include <atomic>
#include <filesystem>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>

#include "rig/rig_controls.h"
#include "rig/session_recorder.h"

namespace rgbt::rig {

class RecordingSwitch final : public CycleSubscriber, public RecordingControl {
 public:
  // Sessions go to `root`/NAME with `session`'s configuration and calibration text.
  RecordingSwitch(const CaptureThread& visible, const CaptureThread& infrared,
                  SessionOptions session, std::filesystem::path root);
  ~RecordingSwitch() override;

  // Loop side: the cycle to the session in progress; nothing when none is.
  void on_cycle(const CycleSample& sample) override;

  // Console side (RecordingControl).
  nlohmann::json start(const std::string& name) override;
  nlohmann::json stop() override;
  nlohmann::json json() const override;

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

}  // namespace rgbt::rig
