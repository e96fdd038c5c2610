// The GPIO backends: the fake's trace and script files, and libgpiod on a gpio-sim chip where
// one is configured.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "drivers/gpio/fake_gpio.h"
#include "drivers/gpio/libgpiod_lines.h"
#include "tests/unit/test_data.h"

namespace rgbt::drivers {
namespace {

TEST(FakeGpio, TraceFilesRoundTripAndBadRowsAreNamed) {
  rt::VirtualClock clock(5);
  FakeGpioLines gpio(clock);
  gpio.set(GpioLine::enable, true);
  clock.advance_ns(10);
  gpio.set(GpioLine::step, true);
  const std::filesystem::path file = test::scratch_folder() / "trace.txt";
  write_gpio_edges(file, gpio.edges());
  EXPECT_EQ(read_gpio_edges(file), gpio.edges());
  std::ofstream(file, std::ios::app) << "20 STEPP 1\n";
  try {
    read_gpio_edges(file);
    FAIL();
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("trace.txt:4: unknown line \"STEPP\""),
              std::string::npos)
        << error.what();
  }
  EXPECT_THROW(gpio.script_inputs({{0, GpioLine::step, true}}), std::invalid_argument);
}

// Toggling lines of an unknown chip could move real hardware, so this runs only on a chip named
// in RGBT_GPIO_SIM_CHIP (a gpio-sim bank with at least 4 lines).
TEST(LibgpiodLines, RequestsDrivesAndReleasesLinesOnAGpioSimChip) {
  bool any_chip = false;
  for (const auto& entry : std::filesystem::directory_iterator("/dev"))
    any_chip = any_chip || entry.path().filename().string().rfind("gpiochip", 0) == 0;
  if (!any_chip) GTEST_SKIP() << "no /dev/gpiochip* on this machine (load gpio-sim to run it)";
  const char* chip = std::getenv("RGBT_GPIO_SIM_CHIP");
  if (chip == nullptr) GTEST_SKIP() << "RGBT_GPIO_SIM_CHIP does not name a gpio-sim chip";
  GpioConfig config;
  for (const GpioLine line : {GpioLine::step, GpioLine::dir, GpioLine::enable, GpioLine::estop}) {
    config[line].chip = chip;
    config[line].offset = static_cast<int>(line == GpioLine::estop ? 3 : static_cast<int>(line));
  }
  config[GpioLine::enable].active_low = true;
  {
    LibgpiodLines lines(config);
    lines.set(GpioLine::enable, true);
    lines.set(GpioLine::step, true);
    EXPECT_FALSE(lines.get(GpioLine::home));  // not wired: never asserted
    try {
      LibgpiodLines again(config);
      FAIL() << "the lines were requested twice";
    } catch (const std::runtime_error& error) {
      EXPECT_NE(std::string(error.what()).find("GPIO STEP"), std::string::npos) << error.what();
    }
  }
  LibgpiodLines after(config);  // released on destruction: requestable again
}

}  // namespace
}  // namespace rgbt::drivers
