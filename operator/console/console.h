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

#include "operator/console/console_settings.h"
#include "operator/console/console_status.h"
#include "operator/console/view_encoder.h"
#include "operator/console/view_frames.h"
#include "operator/http/operator_server.h"
#include "rig/cycle_topic.h"
#include "rig/loop_command.h"
#include "rig/rig_controls.h"

namespace httplib {
struct Response;
}  // namespace httplib

namespace rgbt::op {

class Console {
 public:
  // Listens at once; throws std::runtime_error "console: cannot listen on ADDR:PORT" when it
  // cannot. `width` × `height` is the CCD's frame, which boxes must lie in.
  Console(const ConsoleSettings& settings, rig::TableControl& table, int width, int height);
  ~Console();
  Console(const Console&) = delete;
  Console& operator=(const Console&) = delete;

  rig::CycleSubscriber& view() { return frames_; }
  rig::LoopCommandQueue& commands() { return commands_; }
  // The sessions /api/record/start and stop control; without one they are refused.
  void record_with(rig::RecordingControl* recording) { recording_ = recording; }
  // The drain thread, once a record.
  void observe(const rig::CycleRecord& record) { status_.observe(record); }
  // Before the first record: the running loop's figures, which the status reads.
  void figures_from(const rt::LoopRegistry* figures) { status_.figures_from(figures); }

  int port() const { return server_.port(); }
  std::string url() const { return server_.url(); }
  const std::string& token() const { return server_.token(); }
  const std::string& token_where() const { return server_.token_where(); }

 private:
  void routes();
  void stream_route(const char* path, ViewBand band);
  void event_route();
  void send(const rig::LoopCommand& command);
  nlohmann::json record(const std::function<nlohmann::json(rig::RecordingControl&)>& act);
  void tracking_routes();
  void table_routes();
  void record_routes();
  nlohmann::json status_json() const;
  // A place among max_viewers for a stream (which the loop then copies frames for) or a feed;
  // 503 when all are taken.
  bool admit_viewer(bool stream, httplib::Response& res);
  void release_viewer(bool stream);

  ConsoleSettings settings_;
  rig::TableControl& table_;
  const int width_;
  const int height_;
  ViewFrames frames_;
  ConsoleStatus status_;
  rig::LoopCommandQueue commands_;
  ViewEncoder encoder_;
  rig::RecordingControl* recording_ = nullptr;
  std::atomic<int> viewers_{0};
  std::atomic<int> streams_{0};
  std::atomic<bool> stopping_{false};
  OperatorServer server_;  // last: it stops taking calls before the rest goes
};

}  // namespace rgbt::op
