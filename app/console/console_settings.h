// The operator's console as the configuration's `console:` section and `--console ADDR:PORT` set
// it: where it listens, how much of the rig its live view may take, and who may steer.
#pragma once

#include <string>

namespace rgbt::app {

struct ConsoleSettings {
  static constexpr int any_free_port = -1;  // `--console ADDR:0`: the system picks, the rig says

  std::string address = "127.0.0.1";  // the loopback unless configured otherwise
  int port = 0;                       // 0: no console
  double view_fps = 10;               // each stream's frames a second, at most
  int view_width = 640;               // each stream's width, at most (pixels)
  int max_viewers = 4;                // streams and event feeds at once; the rest get 503
  double jog_rate_deg_s = 10;         // the table's rate while jogged
  std::string token;                  // the token state-changing calls need; empty: from token_file
  std::string token_file;  // read when it exists, else the generated token is written there
  bool read_only_without_token = false;  // views and status without the token
  std::string record_root;  // where /api/record/start makes sessions; empty: no recording control
  int cpu = -1;  // the CPU the console's threads run on; -1: any (keep it off the loop's)

  bool enabled() const { return port != 0; }
};

// "ADDR:PORT" (`--console`, or `option`), into `settings`; throws std::invalid_argument naming
// what is wrong.
void parse_console_listen(const std::string& text, ConsoleSettings& settings,
                          const std::string& option = "--console");

// Whether `address` is one the console can listen on: an IPv4 or IPv6 address, or "localhost".
bool listenable_address(const std::string& address);

// Each of the console's threads calls this first: named "console-" + `role` (as top shows it),
// on its CPU (console.cpu), at niceness `nice`, so that on a busy CPU the operator's picture
// waits, not the loop. Refusals are warnings, as for the loop's own set-up.
void console_thread_setup(const ConsoleSettings& settings, const char* role, int nice);

}  // namespace rgbt::app
