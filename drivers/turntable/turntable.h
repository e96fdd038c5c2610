// The stepper-driven turntable over GPIO: mechanics from configuration, acceleration-limited
// motion to an angle or at a rate, homing, limit switches, a latched e-stop, and an angle
// history so the servo can ask where the table was when a frame was exposed.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <string>
#include <thread>

#include "drivers/gpio/gpio_lines.h"
#include "rt/clock.h"
#include "rt/rt_setup.h"

namespace rgbt::drivers {

struct TurntableMechanics {
  int full_steps_per_turn = 200;
  int microsteps = 16;
  double gear_ratio = 5.0;  // motor turns per table turn
  double max_rate_deg_s = 60.0;
  double max_accel_deg_s2 = 240.0;
  double soft_min_deg = -170.0;  // enforced once homed
  double soft_max_deg = 170.0;
  std::int64_t step_pulse_ns = 2'000;  // A4988 needs ≥ 1 µs, DRV8825 ≥ 1.9 µs
  std::int64_t dir_setup_ns = 1'000;   // A4988 needs ≥ 200 ns, DRV8825 ≥ 650 ns
  double homing_rate_deg_s = 10.0;
  int homing_direction = -1;          // toward the home switch: -1 counter-clockwise, +1 clockwise
  double home_angle_deg = 0.0;        // where the home switch (or that limit switch) closes
  bool home_on_limit_switch = false;  // no home switch: home on the limit switch that way

  double steps_per_degree() const { return full_steps_per_turn * microsteps * gear_ratio / 360.0; }
  // Throws std::invalid_argument naming the field that is out of range.
  void validate() const;
};

enum class TurntableState { disabled, idle, moving, homing, fault };
std::string to_string(TurntableState state);

// The table's step count at a time, kept for every step in a fixed ring. Written by the step
// thread, read by the loop and the simulated cameras, without locks: a reader retries if the
// writer lapped it.
class StepHistory {
 public:
  static constexpr std::size_t capacity = 8192;
  void record(std::int64_t t_ns, std::int64_t position);
  // The position at `t_ns`, interpolated between steps; before the oldest record, the oldest.
  double position_at(std::int64_t t_ns) const;
  // Whether the ring still holds the steps since `t_ns`: once it has wrapped, the position
  // before its oldest record is not known.
  bool covers(std::int64_t t_ns) const;

 private:
  struct Entry {
    std::atomic<std::int64_t> t_ns{0};
    std::atomic<std::int64_t> position{0};
  };
  std::array<Entry, capacity> entries_;
  std::atomic<std::uint64_t> count_{0};
};

class Turntable {
 public:
  Turntable(const TurntableMechanics& mechanics, GpioLines& gpio);
  ~Turntable();  // leaves the lines safe
  Turntable(const Turntable&) = delete;
  Turntable& operator=(const Turntable&) = delete;

  // Commands, from any thread; each takes effect at the next service(). The latest wins,
  // except the e-stop, which is never lost.
  void enable();   // ENABLE on: the driver is healthy and may step
  void disable();  // stops at once and drops ENABLE
  void move_to(double angle_deg);
  void set_rate(double deg_per_s);  // braking before a soft limit
  void stop();                      // ramped down to rest
  void home();
  void estop();        // stops stepping at once, drops ENABLE, latches a fault
  void reset_fault();  // clears a latched fault once the e-stop input is released

  // Emits the edges due at `now_ns` and returns when it next needs to run. Call it from one
  // thread: the step thread (start_thread) or, in simulation, the rig's event loop.
  std::int64_t service(std::int64_t now_ns);
  // The step thread, with its own RT set-up (a refused part is said on stderr).
  void start_thread(rt::Clock& clock, const rt::RtRequest& rt = {});
  void stop_thread();

  const TurntableMechanics& mechanics() const { return m_; }
  double angle_deg() const;
  double angle_at(std::int64_t t_ns) const;
  // Whether angle_at(t_ns) is the table's angle then, not a guess from before the history.
  bool angle_known_at(std::int64_t t_ns) const { return history_.covers(t_ns); }
  double rate_deg_s() const;
  std::int64_t position_steps() const { return position_.load(std::memory_order_acquire); }
  TurntableState state() const { return state_.load(std::memory_order_acquire); }
  // An e-stop asked for has been taken by a service and the table is held by it.
  bool estop_latched() const {
    return !estop_request_.load(std::memory_order_acquire) && state() == TurntableState::fault;
  }
  bool homed() const { return homed_.load(std::memory_order_acquire); }
  // Why the table last stopped on its own: "", "e-stop", "limit switch CW", …
  std::string stop_reason() const;
  // The same literal, for a record that must not allocate (the rig loop's).
  const char* stop_reason_literal() const { return stop_reason_.load(std::memory_order_acquire); }

 private:
  enum class Mode { hold, position, rate, homing };
  struct Command {
    Mode mode = Mode::hold;
    double value = 0.0;
  };

  bool apply_commands();  // true when the goal changed
  double goal_speed(int direction) const;
  int goal_direction() const;
  bool limit_ahead(int direction);
  void latch_fault(const char* why);
  void emit_step(std::int64_t now_ns);
  void plan_next_step(std::int64_t now_ns);
  void come_to_rest();
  std::int64_t wake(std::int64_t now_ns, std::int64_t at_ns) const;

  TurntableMechanics m_;
  GpioLines& gpio_;
  const double steps_per_degree_;
  const double max_speed_;  // steps/s
  const double accel_;      // steps/s²

  // Mailbox from the command threads.
  std::atomic<std::uint64_t> command_seq_{0};
  std::atomic<int> command_mode_{0};
  std::atomic<double> command_value_{0.0};
  std::atomic<bool> enable_request_{false};
  std::atomic<bool> disable_request_{false};
  std::atomic<bool> estop_request_{false};
  std::atomic<bool> reset_request_{false};
  std::uint64_t command_seen_ = 0;

  // Owned by the servicing thread; published through the atomics below.
  Command command_;
  bool enabled_ = false;
  bool faulted_ = false;
  int dir_ = 0;         // the DIR line: +1 clockwise, -1 counter-clockwise, 0 never set
  double speed_ = 0.0;  // steps/s at the last step; 0 at rest
  bool step_high_ = false;
  bool homing_off_switch_ = false;
  std::int64_t step_fall_ns_ = 0;
  std::int64_t next_step_ns_ = 0;
  std::int64_t last_step_ns_ = 0;
  double last_step_speed_ = 0.0;
  std::atomic<std::int64_t> position_{0};
  std::atomic<double> rate_{0.0};
  std::atomic<TurntableState> state_{TurntableState::disabled};
  std::atomic<bool> homed_{false};
  std::atomic<const char*> stop_reason_{""};
  StepHistory history_;

  std::atomic<bool> thread_running_{false};
  std::thread thread_;
};

// Enables the table, homes it and waits on `clock` until it has homed. Throws std::runtime_error
// naming the fault, or the timeout. On the simulated rig's clock the wait runs the step events.
void home_and_wait(Turntable& table, rt::Clock& clock, std::int64_t timeout_ns);
// Moves to `angle_deg` and waits, on `clock`, until the table rests there (within a step).
void move_and_wait(Turntable& table, rt::Clock& clock, double angle_deg, std::int64_t timeout_ns);

}  // namespace rgbt::drivers
