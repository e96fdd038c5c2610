// What an operator's room may do to the rig besides the loop's commands (loop_command.h): read
// the turntable's state, latch and clear its e-stop, which go straight to the table and never wait
// behind a cycle, and start and stop sessions. Interfaces, so that the rooms know nothing of the
// turntable's driver or the session recorder.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace rgbt::drivers {
class Turntable;
}  // namespace rgbt::drivers

namespace rgbt::rig {

// The turntable as the operator reads it.
struct TableStatus {
  double angle_deg = 0.0;
  double rate_deg_s = 0.0;
  std::string state;   // the driver's state, or "e-stop" while one is latched
  std::string reason;  // why it is held, if it is
  bool held = false;   // in fault: nothing moves it until cleared
  bool homed = false;
  double soft_min_deg = 0.0;
  double soft_max_deg = 0.0;
};

class TableControl {
 public:
  virtual ~TableControl() = default;
  virtual TableStatus status() const = 0;
  // Latched at the step thread's next service, as the GPIO line's edge is, whatever the loop
  // does; true once the latch holds, false when it did not within `latch_wait_ms` (the request
  // stands and latches at the next service).
  static constexpr int latch_wait_ms = 100;
  virtual bool estop() = 0;
  // Asks the latch to clear; it clears only once the e-stop input is released too.
  virtual void clear_estop() = 0;
};

// The TableControl of the rig's turntable driver.
class TurntableControl final : public TableControl {
 public:
  explicit TurntableControl(drivers::Turntable& table) : table_(table) {}
  TableStatus status() const override;
  bool estop() override;
  void clear_estop() override;

 private:
  drivers::Turntable& table_;
};

class RecordingControl {
 public:
  virtual ~RecordingControl() = default;
  // Throws std::invalid_argument for a bad name (naming it) and std::runtime_error when it cannot
  // start (one in progress, the folder there, the disk full).
  virtual nlohmann::json start(const std::string& name) = 0;
  // The session finished and closed, with its counts; std::runtime_error when none is under way.
  virtual nlohmann::json stop() = 0;
  // {"active","name","disk_free_bytes"}, and while recording "folder","written","dropped","failure"
  virtual nlohmann::json json() const = 0;
};

}  // namespace rgbt::rig
