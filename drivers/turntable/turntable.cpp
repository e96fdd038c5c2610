// Step generation with an acceleration-limited profile computed a step at a time.
//
// The speed at each step follows v² ← v² ± 2a per step (constant acceleration over one step's
// distance), capped by the rate limit and by the braking curve v² ≤ 2a·d to the goal or soft
// limit d steps away. Following that curve, the table stops exactly on its target.
#include "drivers/turntable/turntable.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace rgbt::drivers {
namespace {

constexpr std::int64_t poll_ns = 1'000'000;  // inputs and commands while at rest

void require(bool ok, const char* field, const std::string& why) {
  if (!ok) throw std::invalid_argument(std::string("turntable: ") + field + " " + why);
}

}  // namespace

void TurntableMechanics::validate() const {
  require(full_steps_per_turn > 0, "full_steps_per_turn", "must be positive");
  require(microsteps > 0, "microsteps", "must be positive");
  require(gear_ratio > 0, "gear_ratio", "must be positive");
  require(max_rate_deg_s > 0, "max_rate_deg_s", "must be positive");
  require(max_accel_deg_s2 > 0, "max_accel_deg_s2", "must be positive");
  require(soft_min_deg < soft_max_deg, "soft_min_deg", "must be below soft_max_deg");
  require(step_pulse_ns >= 1'000, "step_pulse_ns", "must be at least 1000 (A4988: 1 µs)");
  require(dir_setup_ns >= 200, "dir_setup_ns", "must be at least 200 (A4988: 200 ns)");
  require(homing_rate_deg_s > 0 && homing_rate_deg_s <= max_rate_deg_s, "homing_rate_deg_s",
          "must be positive and within max_rate_deg_s");
  require(homing_direction == 1 || homing_direction == -1, "homing_direction", "must be 1 or -1");
  // Homing ends at the home angle; outside the soft limits no move could leave it.
  require(home_angle_deg >= soft_min_deg && home_angle_deg <= soft_max_deg, "home_angle_deg",
          "must lie within soft_min_deg and soft_max_deg");
  const double fastest_steps = max_rate_deg_s * steps_per_degree();
  require(fastest_steps * 2.0 * static_cast<double>(step_pulse_ns) < 1e9, "max_rate_deg_s",
          "asks for steps shorter than two pulse widths");
}

std::string to_string(TurntableState state) {
  switch (state) {
    case TurntableState::disabled:
      return "disabled";
    case TurntableState::idle:
      return "idle";
    case TurntableState::moving:
      return "moving";
    case TurntableState::homing:
      return "homing";
    case TurntableState::fault:
      return "fault";
  }
  return "?";
}

void StepHistory::record(std::int64_t t_ns, std::int64_t position) {
  const std::uint64_t n = count_.load(std::memory_order_relaxed);
  Entry& e = entries_[n % capacity];
  e.t_ns.store(t_ns, std::memory_order_relaxed);
  e.position.store(position, std::memory_order_relaxed);
  count_.store(n + 1, std::memory_order_release);
}

double StepHistory::position_at(std::int64_t t_ns) const {
  while (true) {
    const std::uint64_t n = count_.load(std::memory_order_acquire);
    if (n == 0) return 0.0;
    // Leave a margin the writer may fill while this search runs.
    const std::uint64_t oldest = n > capacity / 2 ? n - capacity / 2 : 0;
    const auto at = [this](std::uint64_t k) -> const Entry& { return entries_[k % capacity]; };
    std::uint64_t lo = oldest;
    std::uint64_t hi = n - 1;
    double result = 0.0;
    if (t_ns <= at(lo).t_ns.load(std::memory_order_relaxed)) {
      result = static_cast<double>(at(lo).position.load(std::memory_order_relaxed));
    } else if (t_ns >= at(hi).t_ns.load(std::memory_order_relaxed)) {
      result = static_cast<double>(at(hi).position.load(std::memory_order_relaxed));
    } else {
      while (hi - lo > 1) {  // at(lo).t < t_ns < at(hi).t
        const std::uint64_t mid = lo + (hi - lo) / 2;
        (at(mid).t_ns.load(std::memory_order_relaxed) <= t_ns ? lo : hi) = mid;
      }
      const auto t0 = static_cast<double>(at(lo).t_ns.load(std::memory_order_relaxed));
      const auto t1 = static_cast<double>(at(hi).t_ns.load(std::memory_order_relaxed));
      const auto p0 = static_cast<double>(at(lo).position.load(std::memory_order_relaxed));
      const auto p1 = static_cast<double>(at(hi).position.load(std::memory_order_relaxed));
      result = p0 + (p1 - p0) * (static_cast<double>(t_ns) - t0) / std::max(1.0, t1 - t0);
    }
    if (count_.load(std::memory_order_acquire) - n < capacity / 2) return result;
  }
}

Turntable::Turntable(const TurntableMechanics& mechanics, GpioLines& gpio)
    : m_(mechanics),
      gpio_(gpio),
      steps_per_degree_(mechanics.steps_per_degree()),
      max_speed_(mechanics.max_rate_deg_s * mechanics.steps_per_degree()),
      accel_(mechanics.max_accel_deg_s2 * mechanics.steps_per_degree()) {
  m_.validate();
  gpio_.make_safe();
  gpio_.set(GpioLine::dir, false);
}

Turntable::~Turntable() {
  stop_thread();
  gpio_.make_safe();
}

void Turntable::enable() { enable_request_.store(true, std::memory_order_release); }
void Turntable::disable() { disable_request_.store(true, std::memory_order_release); }
void Turntable::estop() { estop_request_.store(true, std::memory_order_release); }
void Turntable::reset_fault() { reset_request_.store(true, std::memory_order_release); }

void Turntable::move_to(double angle_deg) {
  command_value_.store(angle_deg, std::memory_order_relaxed);
  command_mode_.store(static_cast<int>(Mode::position), std::memory_order_relaxed);
  command_seq_.fetch_add(1, std::memory_order_release);
}

void Turntable::set_rate(double deg_per_s) {
  command_value_.store(deg_per_s, std::memory_order_relaxed);
  command_mode_.store(static_cast<int>(Mode::rate), std::memory_order_relaxed);
  command_seq_.fetch_add(1, std::memory_order_release);
}

void Turntable::stop() { set_rate(0.0); }

void Turntable::home() {
  command_mode_.store(static_cast<int>(Mode::homing), std::memory_order_relaxed);
  command_seq_.fetch_add(1, std::memory_order_release);
}

double Turntable::angle_deg() const {
  return static_cast<double>(position_steps()) / steps_per_degree_;
}

bool StepHistory::covers(std::int64_t t_ns) const {
  const std::uint64_t n = count_.load(std::memory_order_acquire);
  if (n <= capacity / 2) return true;  // every step since the start is kept
  return t_ns >= entries_[(n - capacity / 2) % capacity].t_ns.load(std::memory_order_relaxed);
}

double Turntable::angle_at(std::int64_t t_ns) const {
  return history_.position_at(t_ns) / steps_per_degree_;
}

double Turntable::rate_deg_s() const { return rate_.load(std::memory_order_acquire); }

std::string Turntable::stop_reason() const { return stop_reason_.load(std::memory_order_acquire); }

void Turntable::latch_fault(const char* why) {
  faulted_ = true;
  enabled_ = false;
  speed_ = 0.0;
  step_high_ = false;
  gpio_.make_safe();
  rate_.store(0.0, std::memory_order_release);
  stop_reason_.store(why, std::memory_order_release);
}

bool Turntable::apply_commands() {
  if (estop_request_.exchange(false, std::memory_order_acq_rel)) latch_fault("e-stop command");
  if (reset_request_.exchange(false, std::memory_order_acq_rel) && faulted_ &&
      !gpio_.get(GpioLine::estop)) {
    faulted_ = false;
    stop_reason_.store("", std::memory_order_release);
  }
  if (disable_request_.exchange(false, std::memory_order_acq_rel)) {
    enabled_ = false;
    speed_ = 0.0;
    gpio_.set(GpioLine::enable, false);
  }
  if (enable_request_.exchange(false, std::memory_order_acq_rel) && !faulted_) {
    enabled_ = true;
    gpio_.set(GpioLine::enable, true);
  }
  const std::uint64_t seq = command_seq_.load(std::memory_order_acquire);
  if (seq == command_seen_) return false;
  command_seen_ = seq;
  command_.mode = static_cast<Mode>(command_mode_.load(std::memory_order_relaxed));
  command_.value = command_value_.load(std::memory_order_relaxed);
  if (command_.mode == Mode::homing) {
    homed_.store(false, std::memory_order_release);
    homing_off_switch_ = gpio_.get(GpioLine::home);
  }
  return true;
}

// The speed (steps/s) to aim for when moving in `direction` from where the table is now.
double Turntable::goal_speed(int direction) const {
  const auto p = static_cast<double>(position_.load(std::memory_order_relaxed));
  const bool homed = homed_.load(std::memory_order_relaxed);
  const auto braking = [this](double steps) {
    return std::sqrt(2.0 * accel_ * std::max(0.0, steps));
  };
  const double limit = direction > 0 ? m_.soft_max_deg : m_.soft_min_deg;
  const double room = homed ? (limit * steps_per_degree_ - p) * direction : 1e18;
  switch (command_.mode) {
    case Mode::hold:
      return 0.0;
    case Mode::position: {
      const double target = std::clamp(command_.value, m_.soft_min_deg, m_.soft_max_deg);
      const double ahead = (std::round(target * steps_per_degree_) - p) * direction;
      return std::min({max_speed_, braking(ahead), braking(room)});
    }
    case Mode::rate:
      if (command_.value * direction <= 0.0) return 0.0;
      return std::min({max_speed_, std::abs(command_.value) * steps_per_degree_, braking(room)});
    case Mode::homing: {
      // Off the switch first when homing starts on it, then onto its closing edge.
      const int toward = homing_off_switch_ ? -m_.homing_direction : m_.homing_direction;
      return direction == toward ? m_.homing_rate_deg_s * steps_per_degree_ : 0.0;
    }
  }
  return 0.0;
}

// Which way to start from rest, if any.
int Turntable::goal_direction() const {
  for (const int direction : {1, -1}) {
    if (goal_speed(direction) > 0.0) return direction;
  }
  return 0;
}

void Turntable::come_to_rest() {
  speed_ = 0.0;
  rate_.store(0.0, std::memory_order_release);
}

// A closed limit switch ahead stops the table at once; when homing onto it, it is the home.
bool Turntable::limit_ahead(int direction) {
  const GpioLine limit = direction > 0 ? GpioLine::limit_cw : GpioLine::limit_ccw;
  const bool homing_here = command_.mode == Mode::homing && direction == m_.homing_direction;
  const bool at_home =
      homing_here && (gpio_.get(GpioLine::home) || (m_.home_on_limit_switch && gpio_.get(limit)));
  if (at_home) {
    const auto home = static_cast<std::int64_t>(std::lround(m_.home_angle_deg * steps_per_degree_));
    position_.store(home, std::memory_order_release);
    history_.record(last_step_ns_, home);  // the angle history follows the new zero
    homed_.store(true, std::memory_order_release);
    command_ = {};
    come_to_rest();
    return true;
  }
  if (!gpio_.get(limit)) return false;
  come_to_rest();
  stop_reason_.store(direction > 0 ? "limit switch CW" : "limit switch CCW",
                     std::memory_order_release);
  return true;
}

void Turntable::emit_step(std::int64_t now_ns) {
  gpio_.set(GpioLine::step, true);
  step_high_ = true;
  step_fall_ns_ = now_ns + m_.step_pulse_ns;
  const std::int64_t p = position_.load(std::memory_order_relaxed) + dir_;
  position_.store(p, std::memory_order_release);
  history_.record(now_ns, p);
  last_step_ns_ = now_ns;
  last_step_speed_ = speed_;
  plan_next_step(now_ns);
}

// The speed at the next step and when it falls due, from the speed at the last one. Run after
// each step and again when a command changes the goal while waiting.
void Turntable::plan_next_step(std::int64_t now_ns) {
  const double u = last_step_speed_;
  // The margin keeps rounding from leaving a last sliver of speed, and so a step past the goal.
  const double slowest = std::sqrt(std::max(0.0, u * u - 2.0 * accel_ * (1.0 + 1e-9)));
  const double fastest = std::sqrt(u * u + 2.0 * accel_);
  const double next = std::clamp(goal_speed(dir_), slowest, fastest);
  if (next <= 1e-9) {  // at rest after the last step: free to start again, either way
    come_to_rest();
    next_step_ns_ = last_step_ns_ + 2 * m_.step_pulse_ns;
    return;
  }
  // Time over one step going from u to `next` as soon as the acceleration allows.
  const double ramp_s = std::abs(next - u) / accel_;
  const double ramp_steps = std::abs(next * next - u * u) / (2.0 * accel_);
  const double interval_s = ramp_s + std::max(0.0, 1.0 - ramp_steps) / next;
  const auto interval_ns =
      std::max(static_cast<std::int64_t>(interval_s * 1e9), 2 * m_.step_pulse_ns);
  next_step_ns_ = std::max(now_ns, last_step_ns_ + interval_ns);
  speed_ = next;
  rate_.store(dir_ * speed_ / steps_per_degree_, std::memory_order_release);
}

std::int64_t Turntable::wake(std::int64_t now_ns, std::int64_t at_ns) const {
  return std::min(at_ns, now_ns + poll_ns);
}

std::int64_t Turntable::service(std::int64_t now_ns) {
  const bool new_goal = apply_commands();
  if (step_high_ && now_ns >= step_fall_ns_) {
    gpio_.set(GpioLine::step, false);
    step_high_ = false;
  }
  if (!faulted_ && gpio_.get(GpioLine::estop)) latch_fault("e-stop input");
  const auto publish = [this](TurntableState s) { state_.store(s, std::memory_order_release); };
  if (faulted_ || !enabled_) {
    publish(faulted_ ? TurntableState::fault : TurntableState::disabled);
    return now_ns + poll_ns;
  }
  publish(command_.mode == Mode::homing ? TurntableState::homing
          : speed_ > 0.0                ? TurntableState::moving
                                        : TurntableState::idle);
  if (step_high_) return step_fall_ns_;
  if (new_goal && speed_ > 0.0) plan_next_step(now_ns);
  if (now_ns < next_step_ns_) return wake(now_ns, next_step_ns_);
  if (speed_ == 0.0) {
    const int direction = goal_direction();
    if (direction == 0) return now_ns + poll_ns;
    if (direction != dir_) {  // DIR settles before the next rising STEP edge
      gpio_.set(GpioLine::dir, direction > 0);
      dir_ = direction;
      next_step_ns_ = now_ns + m_.dir_setup_ns;
      return next_step_ns_;
    }
  }
  if (homing_off_switch_ && !gpio_.get(GpioLine::home)) {
    homing_off_switch_ = false;  // off the switch: turn back onto it
    come_to_rest();
    return now_ns + poll_ns;
  }
  if (limit_ahead(dir_)) return now_ns + poll_ns;
  emit_step(now_ns);
  return step_fall_ns_;
}

void Turntable::start_thread(rt::Clock& clock, const rt::RtRequest& rt) {
  thread_running_.store(true, std::memory_order_release);
  thread_ = std::thread([this, &clock, rt] {
    for (const std::string& warning : rt::apply_rt(rt))
      std::fprintf(stderr, "warning: step thread: %s\n", warning.c_str());
    while (thread_running_.load(std::memory_order_acquire))
      clock.sleep_until_ns(service(clock.now_ns()));
  });
}

void Turntable::stop_thread() {
  thread_running_.store(false, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

namespace {

// Sleeps on `clock` until `done` holds; throws naming `what` on a fault or at the timeout.
template <typename Done>
void wait_for(const Turntable& table, rt::Clock& clock, std::int64_t timeout_ns,
              const std::string& what, Done done) {
  const std::int64_t give_up = clock.now_ns() + timeout_ns;
  while (!done() && clock.now_ns() < give_up) {
    if (table.state() == TurntableState::fault)
      throw std::runtime_error("turntable: " + table.stop_reason() + " while " + what);
    clock.sleep_until_ns(clock.now_ns() + 10'000'000);
  }
  if (!done())
    throw std::runtime_error("turntable: " + what + " did not finish in " +
                             std::to_string(timeout_ns / 1'000'000'000) + " s");
}

}  // namespace

void home_and_wait(Turntable& table, rt::Clock& clock, std::int64_t timeout_ns) {
  table.enable();
  table.home();
  wait_for(table, clock, timeout_ns, "homing", [&table] { return table.homed(); });
}

void move_and_wait(Turntable& table, rt::Clock& clock, double angle_deg, std::int64_t timeout_ns) {
  table.enable();
  table.move_to(angle_deg);
  const double step_deg = 1.0 / table.mechanics().steps_per_degree();
  wait_for(table, clock, timeout_ns, "moving to " + std::to_string(angle_deg) + "°", [&] {
    return table.state() == TurntableState::idle &&
           std::abs(table.angle_deg() - angle_deg) <= step_deg;
  });
}

}  // namespace rgbt::drivers
