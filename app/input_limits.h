// The bounds on what the rig takes from its files and its command line, each with its reason, in
// one place: the configuration's reader and the commands' options check against the same ones.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace rgbt::app {

// The values a number may take: from `min` to `max`, each end included unless marked open, and
// why the ends are where they are (the error says it).
struct Range {
  double min;
  double max;
  const char* why = "";
  bool min_open = false;
  bool max_open = false;

  // False for NaN: no comparison holds for it.
  bool holds(double v) const {
    return (min_open ? v > min : v >= min) && (max_open ? v < max : v <= max);
  }
  // "[2, 32]", "(0, 180)"
  std::string text() const;
  // "VALUE is outside RANGE (WHY)"
  std::string refusal(const std::string& value) const;
};

// The files the configuration and calibration are read from: both are a few kilobytes
// (config/rig.yaml with every comment is under 4 KiB); the cap keeps the parser's memory bounded
// whatever file is named, a device or a FIFO included.
inline constexpr std::size_t max_yaml_file_bytes = 64 * 1024;
// No setting holds more (a calibration sweep of one position per 2° of the table's whole turn
// has 180): a longer list is a mistake, and each element costs the parser hundreds of bytes.
inline constexpr std::size_t max_yaml_list_length = 256;

// A camera's (or the simulated rig's) frame: 32 px is the smallest the tracker's patch grid and
// the drift estimator's search fit in; 4096 px the largest the frame pools are sized for (a
// 4096×4096 pair with its slots is already about 400 MB).
inline const Range frame_side_px{32, 4096, "32: the tracker's patch grid; 4096: the frame pools"};
// The simulated thermal camera's frame, rate and lens; 0 takes the CCD's size or field of view.
inline const Range thermal_side_px{0, 4096, "0: the CCD's; else as a camera's frame side"};
// From a Lepton's 8.7 Hz (under 9, the export limit) and below, to a Boson's 60 Hz and above.
inline const Range thermal_fps{1, 1000, "frames per second", false, false};
inline const Range thermal_hfov_deg{0, 180, "0: the CCD's; else a pinhole lens", false, true};
// V4L2 buffers asked for: streaming needs 2, and the kernel hands out at most 32 (VIDEO_MAX_FRAME).
inline const Range camera_buffers{2, 32, "2: V4L2 streaming; 32: VIDEO_MAX_FRAME"};
inline const Range camera_fps{1, 1000, "whole frames per second, as V4L2 asks for them"};
// The nominal rate a raw container records: 0 says the recording does not know it.
inline const Range recorded_fps{0, 1000, "0: unknown; else frames per second"};
// A pinhole lens's field of view lies strictly between nothing and a half-turn.
inline const Range field_of_view_deg{0, 180, "a pinhole lens", true, true};
inline const Range probability{0, 1, "a probability"};
inline const Range fraction{0, 1, "a fraction"};
// A whole number of seconds up to 31 days; longer runs are `--seconds 0`, until stopped.
// Frames averaged per calibration target position (`calibrate --frames`, `calibration.frames`).
inline const Range averaged_frames{1, 1000, "frames averaged per position"};
// The drift estimator's search and decimation (`align`, `calibration.drift_*`).
inline const Range drift_search_px{1, 64, "pixels"};
inline const Range drift_decimation{1, 8, "1: full size"};
// A generated or tracked sequence's length: the longest benchmark sequence has under 10,000.
inline const Range sequence_frames{1, 100'000, "at least one frame"};
inline const Range parallel_jobs{1, 256, "threads"};
inline const Range fifo_priority{0, 99, "0: none; SCHED_FIFO's priorities are 1-99"};
inline const Range cpu_number{-1, 1023, "-1: any; a CPU set holds 1024"};
inline const Range run_seconds{0, 31 * 24 * 3600.0, "0: until stopped; at most 31 days"};
inline const Range run_cycles{1, 1e12, "at least one cycle"};
// The console's TCP port (`--console`, `console.port`); 0 in the configuration: no console.
inline const Range console_port{0, 65535, "0: no console; else a TCP port"};
// A console token shorter than this could be guessed over the network in reasonable time.
inline constexpr std::size_t min_console_token_chars = 16;

}  // namespace rgbt::app
