// A file-backed camera: recorded frames (image folder or raw container) served through the
// Camera seam, paced by their timestamps or a nominal rate on a given clock, with seeded faults.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "drivers/camera/camera.h"
#include "drivers/camera/recorded_frames.h"
#include "rt/clock.h"
#include "rt/seeded_random.h"

namespace rgbt::drivers {

// Misbehaviour of a real camera, drawn from one seeded generator so a run repeats exactly.
struct FileCameraFaults {
  std::uint64_t seed = 1;
  int drop_every = 0;             // skip every Nth frame
  double drop_probability = 0.0;  // skip frames at random
  int stall_every = 0;            // every Nth frame arrives stall_ms late; those due during the
  double stall_ms = 0.0;          // stall follow at once (their timestamps stay true)
  int corrupt_every = 0;          // every Nth frame has a torn band of random bytes
  double jitter_us = 0.0;         // timestamps off by up to ± this, uniformly
  double flat_field_every_s = 0;  // a thermal camera's flat-field pause: no frames for
  double flat_field_ms = 0.0;     // flat_field_ms, every flat_field_every_s of stream time
};

// Parses "drop_every=10,stall_every=50,stall_ms=80,seed=3" (keys as the fields above); throws
// std::invalid_argument naming the key for an unknown key or a value that is not a number.
FileCameraFaults parse_faults(std::string_view spec);

enum class Pacing {
  recorded,  // by the recording's timestamps (the nominal rate when it has none)
  nominal,   // at `fps`
  unpaced,   // as fast as the consumer asks
};

struct FileCameraOptions {
  Pacing pacing = Pacing::recorded;
  double fps = 0.0;              // 0: the recording's own rate, else 30
  bool loop = false;             // at the end: start again, or report `lost` from then on
  std::size_t first_frames = 0;  // nonzero: only the first frames of an image folder
  FileCameraFaults faults;
};

class FileCamera final : public Camera {
 public:
  // On a virtual clock, paced frames come as fast as they are asked for, with the same
  // timestamps every run.
  explicit FileCamera(FileCameraOptions options = {}, rt::Clock& clock = rt::monotonic_clock());

  // `config.device` is the folder or container; the rest is replaced by what the recording is.
  void configure(const CameraConfig& config) override;
  const CameraConfig& granted() const override { return granted_; }
  void start() override;
  NextStatus next(std::int64_t deadline_ns, CameraFrame& frame) override;
  void release(const CameraFrame&) override {}
  void stop() override { streaming_ = false; }
  const CameraCounters& counters() const override { return counters_; }
  std::string identity() const override { return "recording " + granted_.device; }

  std::size_t frames() const { return recording_ ? recording_->frames() : 0; }

 private:
  // The next frame's exposure, delivery time and faults, drawn once however often it is awaited.
  struct Planned {
    bool ready = false;
    std::int64_t exposure_ns = 0;
    std::int64_t deliver_ns = 0;
    bool drop = false;
    bool corrupt = false;
    std::int64_t jitter_ns = 0;
  };

  std::optional<std::int64_t> offset_ns(std::uint64_t sequence) const;
  bool in_flat_field_pause(std::int64_t offset) const;
  void plan_next(std::int64_t offset);
  void fill(CameraFrame& frame);

  FileCameraOptions options_;
  rt::Clock& clock_;
  CameraConfig granted_;
  std::unique_ptr<RecordedFrames> recording_;
  double fps_ = 30.0;
  bool by_timestamps_ = false;
  std::int64_t lap_ns_ = 0;         // the recording's duration, when looping on timestamps
  std::vector<std::uint8_t> torn_;  // the corrupted copy of a frame
  bool streaming_ = false;
  std::uint64_t sequence_ = 0;  // frames served or skipped since start
  std::int64_t start_ns_ = 0;
  std::int64_t stalled_until_ns_ = 0;
  rt::SeededRandom random_;
  Planned planned_;
  CameraCounters counters_;
  std::uint64_t dropped_at_delivery_ = 0;
};

}  // namespace rgbt::drivers
