// A dataset capture session in the RGBT234 layout, written off the RT thread: the loop offers
// each tracked pair, the recorder copies it into one of a fixed set of slots (or drops it and
// counts the drop when the disk is slow), and its own thread writes it out.
//
//   SESSION/visible/00001v.png      BGR, lossless
//   SESSION/infrared/00001i.png     16-bit counts when the camera gives them, else 8-bit
//   SESSION/visible/timestamps.txt  capture times (ns), one line per frame; infrared/ alike
//   SESSION/turntable.txt           the table's angle (degrees) at each CCD frame's exposure
//   SESSION/visible.txt             the tracker's boxes, x,y,w,h: first-stage annotations
//   SESSION/infrared.txt            the same boxes (the pair is registered)
//   SESSION/tracker.txt             the tracker's confidence, modality weights and state,
//                                   c,r_v,r_i,state (sessions from before the states: c,r_v,r_i)
//   SESSION/session.yaml            software version, start time, configuration, counts
//
// Crash safety: each image is written to a temporary name and renamed, then one line is
// appended to each text file; a frame is complete when its line is in all of them. Text files
// are flushed every frame and fsync'ed every `fsync_every` frames and at the end, so a power
// loss costs at most that many frames' lines and never a torn image (docs/sessions.md).
//
// One writer at a time holds the session's lock. An append continues only a session this
// software recorded, complete (never trimmed on the way), with the same frame sizes and pixel
// types; each run is one segment of session.yaml with its own start, configuration and counts.
#pragma once

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>

#include "rig/capture_thread.h"
#include "rig/rig_loop.h"
#include "rig/session_folder.h"
#include "rt/spsc_ring.h"

namespace rgbt::rig {

struct SessionOptions {
  std::filesystem::path folder;
  bool append = false;  // continue a session already there, numbering on, as a new segment
  int fsync_every = 30;
  // On a virtual clock nothing is live to keep up with: on_cycle() waits for the disk instead of
  // dropping, so the session holds every cycle's pair whatever the machine's load.
  bool wait_for_disk = false;
  std::string configuration;  // the configuration in force, as text, kept in session.yaml
  std::string calibration;    // the `calibration:` block in force, as YAML
};

class SessionRecorder final : public CycleSubscriber {
 public:
  static constexpr int slots = 16;

  // Creates the folder, or refuses an existing one without `append`; with `append`, refuses
  // (before writing anything) a folder that is not a session, an interrupted one, one whose
  // frames differ from the two captures', and one another writer holds.
  SessionRecorder(const SessionOptions& options, const CaptureThread& visible,
                  const CaptureThread& infrared);
  ~SessionRecorder() override;  // finishes writing what was offered, then the metadata
  SessionRecorder(const SessionRecorder&) = delete;
  SessionRecorder& operator=(const SessionRecorder&) = delete;

  // Loop side, never blocking (unless wait_for_disk): copies a tracked pair into a free slot, or
  // counts a drop.
  void on_cycle(const CycleSample& sample) override;
  void finish();

  std::uint64_t written() const { return written_.load(std::memory_order_acquire); }
  std::uint64_t dropped() const { return dropped_.load(std::memory_order_acquire); }
  // Set when writing failed (disk full): recording stopped, tracking goes on.
  std::string failure() const;

 private:
  struct Slot {
    cv::Mat visible;
    cv::Mat infrared;  // 16-bit when the camera gives counts, else 8-bit
    std::int64_t visible_ns = 0;
    std::int64_t infrared_ns = 0;
    Box box;
    double table_deg = 0.0;
    double confidence = 0.0;
    TrackState state = TrackState::lost;
    double visible_weight = 0.0;
    double infrared_weight = 0.0;
  };
  void continue_session();
  void write(const Slot& slot);
  void write_metadata();
  void append_line(std::FILE* file, const std::string& line);
  void run();

  SessionOptions options_;
  std::array<Slot, slots> slots_;
  rt::SpscRing<int, 32> ready_;
  rt::SpscRing<int, 32> free_;
  std::array<std::FILE*, session_text_files.size()> files_{};  // in session_text_files' order
  bool tracker_record_ = true;  // tracker.txt is written (not when appending to an older session)
  std::uint64_t next_number_ = 1;
  std::int64_t last_stamp_ns_ = 0;  // the session's last timestamp, when appending
  std::int64_t stamp_shift_ns_ = 0;
  std::string started_;
  std::string earlier_segments_;  // session.yaml's segments before this run's, verbatim
  std::optional<SessionLock> lock_;
  std::atomic<std::uint64_t> written_{0};
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<bool> failed_{false};
  std::string failure_;
  std::atomic<bool> running_{true};
  std::thread thread_;
};

}  // namespace rgbt::rig
