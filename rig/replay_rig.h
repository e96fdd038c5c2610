// The replay's rig (`rgbt-rig replay`): a capture session or a benchmark sequence played back
// through file-backed cameras, paced by the recorded timestamps (or a rate), with the simulated
// stepper behind the fake GPIO under the real turntable driver, whose edges a replay writes out.
#pragma once

#include <filesystem>
#include <optional>

#include "drivers/camera/file_camera.h"
#include "drivers/sim/simulator.h"
#include "rig/rig.h"

namespace rgbt::rig {

struct ReplaySource {
  std::filesystem::path folder;  // visible/ and infrared/
  std::size_t frames = 0;        // the first so many frames; 0: all (a sequence)
  double fps = 30.0;             // for frames without timestamps
  bool virtual_time = true;      // flat out and deterministic; else paced on the real clock
};

class ReplayRig final : public Rig {
 public:
  // Homes the table as it is built, before the recorded frames' time begins: on the virtual clock
  // the homing's seconds would otherwise pass over the first frames.
  ReplayRig(const ReplaySource& source, const drivers::TurntableMechanics& mechanics,
            double hfov_deg);
  ~ReplayRig() override;

  rt::Clock& clock() override { return sim_; }
  drivers::FileCamera& ccd() override { return ccd_; }
  drivers::FileCamera& thermal() override { return thermal_; }
  drivers::Turntable& table() override { return table_; }
  double focal_px() override;
  // Homed already, when it was built.
  void home() override {}

  // Every STEP, DIR and ENABLE edge the driver made (docs/gpio-trace.md), to `file`; how many
  // later edges were not kept, the trace's store being full.
  std::size_t write_gpio_trace(const std::filesystem::path& file);

 private:
  std::optional<rt::VirtualClock> virtual_clock_;
  drivers::sim::Simulator sim_;
  drivers::Turntable table_;
  drivers::FileCamera ccd_;
  drivers::FileCamera thermal_;
  double hfov_deg_;
};

}  // namespace rgbt::rig
