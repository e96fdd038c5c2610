// The operator's console, served by the running rig on its own threads: the compiled-in page,
// the live view of both bands and their blend (MJPEG), the loop's status (JSON and server-sent
// events), and the calls that retarget the tracker, stop it, jog, stop and home the table, and
// latch and clear the software e-stop (docs/console.md). State-changing calls need the token.
// The loop never waits for it: frames come through ViewFrames, commands go through a
// LoopCommandQueue, the e-stop straight to the turntable's own lock-free mailbox.
#pragma once

#include <atomic>
#include <functional>
#include <string>

#include "app/console/console_settings.h"
#include "app/console/console_status.h"
#include "app/console/operator_server.h"
#include "app/console/recording_switch.h"
#include "app/console/view_encoder.h"
#include "app/console/view_frames.h"
#include "app/loop_command.h"
#include "drivers/turntable/turntable.h"

namespace httplib {
struct Response;
}  // namespace httplib

namespace rgbt::app {

class RigLoop;

class Console {
 public:
  // Listens at once; throws std::runtime_error "console: cannot listen on ADDR:PORT" when it
  // cannot. `width` × `height` is the CCD's frame, which boxes must lie in.
  Console(const ConsoleSettings& settings, drivers::Turntable& table, int width, int height);
  ~Console();
  Console(const Console&) = delete;
  Console& operator=(const Console&) = delete;

  ViewTap& view() { return frames_; }
  LoopCommandQueue& commands() { return commands_; }
  // The sessions /api/record/start and stop control; without one they are refused.
  void record_with(RecordingSwitch* recording) { recording_ = recording; }
  // The drain thread, once a record.
  void observe(const CycleRecord& record, const LoopCounters& counters) {
    status_.observe(record, counters);
  }

  int port() const { return server_.port(); }
  std::string url() const { return server_.url(); }
  const std::string& token() const { return server_.token(); }
  const std::string& token_where() const { return server_.token_where(); }

 private:
  void routes();
  void stream_route(const char* path, ViewBand band);
  void event_route();
  void send(const LoopCommand& command);
  nlohmann::json record(const std::function<nlohmann::json(RecordingSwitch&)>& act);
  void tracking_routes();
  void table_routes();
  void record_routes();
  nlohmann::json status_json() const;
  // A place among max_viewers for a stream (which the loop then copies frames for) or a feed;
  // 503 when all are taken.
  bool admit_viewer(bool stream, httplib::Response& res);
  void release_viewer(bool stream);

  ConsoleSettings settings_;
  drivers::Turntable& table_;
  const int width_;
  const int height_;
  ViewFrames frames_;
  ConsoleStatus status_;
  LoopCommandQueue commands_;
  ViewEncoder encoder_;
  RecordingSwitch* recording_ = nullptr;
  std::atomic<int> viewers_{0};
  std::atomic<int> streams_{0};
  std::atomic<bool> stopping_{false};
  OperatorServer server_;  // last: it stops taking calls before the rest goes
};

// Connects `console` to `loop`, its view and its commands; the observer returned, called with
// each cycle's record on the drain thread (LoopRun::on_record), keeps the console's status.
std::function<void(const CycleRecord&)> attach_console(Console& console, RigLoop& loop);

}  // namespace rgbt::app
