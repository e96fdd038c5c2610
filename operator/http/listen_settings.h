// Where an operator's room (the console, the annotation workbench) listens and who may steer it:
// the listening half of the configuration's `console:` section, `--console ADDR:PORT` and
// `annotate --listen`.
#pragma once

#include <cstddef>
#include <string>

#include "base/range.h"

namespace rgbt::op {

// The TCP port (`--console`, `console.port`); 0 in the configuration: no listener.
inline const base::Range listen_port{0, 65535, "0: no console; else a TCP port"};
// A token shorter than this could be guessed over the network in reasonable time.
inline constexpr std::size_t min_token_chars = 16;

struct ListenSettings {
  static constexpr int any_free_port = -1;  // `--console ADDR:0`: the system picks, the rig says

  std::string address = "127.0.0.1";  // the loopback unless configured otherwise
  int port = 0;                       // 0: not listening
  std::string token;                  // the token state-changing calls need; empty: from token_file
  std::string token_file;  // read when it exists, else the generated token is written there
  bool read_only_without_token = false;  // views and status without the token
  int cpu = -1;  // the CPU the room's threads run on; -1: any (keep it off the loop's)

  bool enabled() const { return port != 0; }
};

// "ADDR:PORT" (`--console`, or `option`), into `settings`; throws std::invalid_argument naming
// what is wrong.
void parse_listen(const std::string& text, ListenSettings& settings,
                  const std::string& option = "--console");

// Whether `address` is one a room can listen on: an IPv4 or IPv6 address, or "localhost".
bool listenable_address(const std::string& address);

// Each of the room's threads calls this first: named "console-" + `role` (as top shows it),
// on its CPU (console.cpu), at niceness `nice`, so that on a busy CPU the operator's picture
// waits, not the loop. Refusals are warnings, as for the loop's own set-up.
void operator_thread_setup(const ListenSettings& settings, const char* role, int nice);

}  // namespace rgbt::op
