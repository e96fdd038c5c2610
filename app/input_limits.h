// The bounds on what the rig takes from its files and its command line, each with its reason, in
// one place: the configuration's reader and the commands' options check against the same ones.
#pragma once

#include <cstddef>
#include <cstdint>

#include "base/range.h"

namespace rgbt::app {

using base::frame_side_px;
using base::Range;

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

}  // namespace rgbt::app
