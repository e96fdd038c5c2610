// The turntable driver against the fake GPIO and the simulated stepper, on a virtual clock:
// the pulse train's timing, ramps within the limits and without overshoot, soft and hard
// limits, homing, the e-stop's latency and latch, ENABLE, and the angle history.
#include "drivers/turntable/turntable.h"

#include <gtest/gtest.h>

#include <cmath>

#include "drivers/gpio/fake_gpio.h"
#include "drivers/sim/turntable_plant.h"

namespace rgbt::drivers {
namespace {

constexpr std::int64_t second = 1'000'000'000;

sim::PlantConfig plant_for(const TurntableMechanics& m, double start_deg = 0.0) {
  sim::PlantConfig p;
  p.steps_per_degree = m.steps_per_degree();
  p.start_angle_deg = start_deg;
  p.limit_ccw_deg = -175.0;
  p.limit_cw_deg = 175.0;
  p.home_deg = m.home_angle_deg;
  return p;
}

// The table, its GPIO and the simulated stepper, run by service() on a virtual clock.
struct Rig {
  explicit Rig(TurntableMechanics mechanics = {}, double start_deg = 0.0)
      : m(mechanics), plant(gpio, plant_for(m, start_deg)), table(m, gpio) {}

  void run_for(double seconds) {
    const std::int64_t end = clock.now_ns() + static_cast<std::int64_t>(seconds * 1e9);
    while (clock.now_ns() < end) clock.sleep_until_ns(std::min(table.service(clock.now_ns()), end));
  }
  // Homes from wherever the plant started, so soft limits apply.
  void homed() {
    table.enable();
    table.home();
    run_for(60.0);
    ASSERT_TRUE(table.homed());
  }
  std::vector<std::int64_t> step_rises() const {
    std::vector<std::int64_t> rises;
    for (const GpioEdge& e : gpio.edges())
      if (e.line == GpioLine::step && e.asserted) rises.push_back(e.t_ns);
    return rises;
  }

  rt::VirtualClock clock{1'000 * second};
  TurntableMechanics m;
  FakeGpioLines gpio{clock};
  sim::TurntablePlant plant;
  Turntable table;
};

TEST(Turntable, PulseTrainKeepsPulseWidthAndDirSetup) {
  Rig rig;
  rig.table.enable();
  rig.table.move_to(10.0);
  rig.run_for(2.0);
  rig.table.move_to(-5.0);
  rig.run_for(2.0);
  std::int64_t rose = 0;
  std::int64_t dir_changed = 0;
  bool high = false;
  int dir_changes = 0;
  for (const GpioEdge& e : rig.gpio.edges()) {
    if (e.line == GpioLine::dir) {
      EXPECT_FALSE(high) << "DIR changed during a pulse at " << e.t_ns;
      dir_changed = e.t_ns;
      ++dir_changes;
    } else if (e.line == GpioLine::step && e.asserted) {
      EXPECT_GE(e.t_ns - dir_changed, rig.m.dir_setup_ns);
      rose = e.t_ns;
      high = true;
    } else if (e.line == GpioLine::step) {
      EXPECT_GE(e.t_ns - rose, rig.m.step_pulse_ns);
      high = false;
    }
  }
  EXPECT_EQ(dir_changes, 2);
  EXPECT_EQ(rig.plant.short_pulses(), 0u);
  EXPECT_EQ(rig.plant.dir_setup_violations(), 0u);
  EXPECT_NEAR(rig.plant.angle_deg(), -5.0, 0.5 / rig.m.steps_per_degree());
}

TEST(Turntable, RampStaysWithinTheRateAndAccelerationLimits) {
  Rig rig;
  rig.table.enable();
  rig.table.move_to(90.0);
  rig.run_for(4.0);
  const std::vector<std::int64_t> rises = rig.step_rises();
  const double spd = rig.m.steps_per_degree();
  ASSERT_EQ(static_cast<double>(rises.size()), std::round(90.0 * spd));
  double fastest = 0.0;
  double hardest = 0.0;
  for (std::size_t k = 2; k < rises.size(); ++k) {
    const double v0 = 1e9 / static_cast<double>(rises[k - 1] - rises[k - 2]);
    const double v1 = 1e9 / static_cast<double>(rises[k] - rises[k - 1]);
    const double dt = static_cast<double>(rises[k] - rises[k - 2]) / 2e9;
    fastest = std::max(fastest, v1 / spd);
    hardest = std::max(hardest, std::abs(v1 - v0) / dt / spd);
  }
  EXPECT_LE(fastest, rig.m.max_rate_deg_s * 1.001);
  EXPECT_GE(fastest, rig.m.max_rate_deg_s * 0.99);  // it does cruise at the limit
  EXPECT_LE(hardest, rig.m.max_accel_deg_s2 * 1.02);
}

TEST(Turntable, ReachesItsTargetWithoutOvershoot) {
  for (const double target : {0.0225, 1.0, 7.3, 45.0, -30.0}) {
    Rig rig;
    rig.table.enable();
    rig.table.move_to(target);
    std::int64_t furthest = 0;
    for (int k = 0; k < 400; ++k) {
      rig.run_for(0.01);
      furthest = target > 0 ? std::max(furthest, rig.plant.steps())
                            : std::min(furthest, rig.plant.steps());
    }
    const auto goal = static_cast<std::int64_t>(std::lround(target * rig.m.steps_per_degree()));
    EXPECT_EQ(rig.plant.steps(), goal) << target;
    EXPECT_EQ(furthest, goal) << target;
    EXPECT_EQ(rig.table.state(), TurntableState::idle);
  }
}

TEST(Turntable, HomesOntoTheSwitchFromEitherSide) {
  for (const double start : {37.0, -12.0}) {
    Rig rig({}, start);
    rig.homed();
    // The switch closes at 0°; the homing speed overshoots it by at most a step.
    EXPECT_NEAR(rig.plant.angle_deg(), 0.0, 1.0 / rig.m.steps_per_degree()) << start;
    EXPECT_EQ(rig.table.position_steps(), 0);
  }
}

TEST(Turntable, SoftLimitStopsARateCommandExactly) {
  Rig rig;
  rig.homed();
  rig.table.set_rate(60.0);
  rig.run_for(6.0);
  EXPECT_EQ(rig.table.position_steps(), std::lround(rig.m.soft_max_deg * rig.m.steps_per_degree()));
  rig.table.move_to(500.0);  // beyond the limit: clamped to it
  rig.run_for(1.0);
  EXPECT_EQ(rig.table.position_steps(), std::lround(rig.m.soft_max_deg * rig.m.steps_per_degree()));
}

TEST(Turntable, ALimitSwitchStopsThatDirectionOnly) {
  TurntableMechanics m;
  m.soft_max_deg = 300.0;  // past the switch at 175°, as after a bad homing
  Rig rig(m, 170.0);
  rig.table.enable();
  rig.table.set_rate(20.0);
  rig.run_for(2.0);
  EXPECT_NEAR(rig.plant.angle_deg(), 175.0, 0.05);
  EXPECT_EQ(rig.table.stop_reason(), "limit switch CW");
  rig.table.set_rate(-20.0);
  rig.run_for(1.0);
  EXPECT_LT(rig.plant.angle_deg(), 165.0);
}

TEST(Turntable, EstopStopsWithinOneStepPeriodAndLatches) {
  Rig rig;
  rig.table.enable();
  rig.table.set_rate(40.0);
  rig.run_for(1.0);  // cruising
  const std::int64_t pressed = rig.clock.now_ns() + 1234567;
  rig.gpio.script_inputs(
      {{pressed, GpioLine::estop, true}, {pressed + second, GpioLine::estop, false}});
  rig.run_for(0.5);
  const std::vector<std::int64_t> rises = rig.step_rises();
  const double period = 1e9 / (40.0 * rig.m.steps_per_degree());
  EXPECT_LT(static_cast<double>(rises.back() - pressed), period);
  std::int64_t enable_off = 0;
  for (const GpioEdge& e : rig.gpio.edges())
    if (e.line == GpioLine::enable && !e.asserted) enable_off = e.t_ns;
  EXPECT_LE(static_cast<double>(enable_off - pressed), period);
  EXPECT_EQ(rig.table.state(), TurntableState::fault);
  EXPECT_EQ(rig.table.stop_reason(), "e-stop input");
  EXPECT_EQ(rig.table.rate_deg_s(), 0.0);  // stopped, and read as stopped
  // Released, still latched: no motion, no ENABLE, until reset and enable.
  rig.run_for(1.0);
  rig.table.enable();
  rig.run_for(0.5);
  EXPECT_EQ(rig.step_rises().size(), rises.size());
  EXPECT_FALSE(rig.gpio.level(GpioLine::enable));
  rig.table.reset_fault();
  rig.table.enable();
  rig.run_for(0.5);
  EXPECT_TRUE(rig.gpio.level(GpioLine::enable));
  EXPECT_GT(rig.step_rises().size(), rises.size());
}

TEST(Turntable, StepsOnlyWithEnableOn) {
  Rig rig;
  rig.table.move_to(5.0);
  rig.run_for(1.0);
  EXPECT_TRUE(rig.step_rises().empty());
  EXPECT_EQ(rig.table.state(), TurntableState::disabled);
  rig.table.enable();
  rig.run_for(1.0);
  EXPECT_EQ(rig.plant.steps_while_disabled(), 0u);
  EXPECT_NEAR(rig.plant.angle_deg(), 5.0, 0.05);
  rig.table.disable();
  rig.run_for(0.01);
  EXPECT_FALSE(rig.gpio.level(GpioLine::enable));
}

// A crawl (one step every few seconds) must not hold up the next command until its step is due.
TEST(Turntable, AnswersANewCommandAtOnceFromACrawl) {
  Rig rig;
  rig.table.enable();
  rig.table.set_rate(0.01);
  rig.run_for(0.1);
  rig.table.set_rate(-20.0);
  rig.run_for(0.5);
  EXPECT_LT(rig.table.angle_deg(), -2.0);
}

TEST(Turntable, TellsWhereTheTableWasAtAnEarlierTime) {
  Rig rig;
  rig.table.enable();
  rig.table.set_rate(30.0);
  rig.run_for(1.0);
  const std::int64_t then = rig.clock.now_ns();
  const double angle_then = rig.table.angle_deg();
  rig.run_for(0.5);
  EXPECT_NEAR(rig.table.angle_at(then), angle_then, 1.0 / rig.m.steps_per_degree());
  EXPECT_NEAR(rig.table.angle_at(then - second / 2), angle_then - 15.0, 0.5);
}

TEST(Turntable, RefusesMechanicsAChipCannotFollow) {
  TurntableMechanics m;
  m.step_pulse_ns = 500;
  EXPECT_THROW(m.validate(), std::invalid_argument);
  m = {};
  m.soft_min_deg = 10.0;
  m.soft_max_deg = -10.0;
  try {
    m.validate();
    FAIL();
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("soft_min_deg"), std::string::npos);
  }
}

TEST(Turntable, RunsOnItsOwnThreadInRealTime) {
  FakeGpioLines gpio(rt::monotonic_clock());
  TurntableMechanics m;
  sim::TurntablePlant plant(gpio, plant_for(m));
  Turntable table(m, gpio);
  table.start_thread(rt::monotonic_clock());
  table.enable();
  table.move_to(3.0);
  const std::int64_t give_up = rt::monotonic_ns() + 5 * second;
  while (table.position_steps() != std::lround(3.0 * m.steps_per_degree()) &&
         rt::monotonic_ns() < give_up)
    rt::sleep_until_ns(rt::monotonic_ns() + 1'000'000);
  table.stop_thread();
  EXPECT_NEAR(plant.angle_deg(), 3.0, 0.05);
  EXPECT_EQ(plant.short_pulses(), 0u);
}

}  // namespace
}  // namespace rgbt::drivers
