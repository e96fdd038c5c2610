// The operator's console as the configuration's `console:` section sets it: where it listens
// (ListenSettings), how much of the rig its live view may take, how fast a jog turns, and where
// its sessions go.
#pragma once

#include <string>

#include "operator/http/listen_settings.h"

namespace rgbt::op {

struct ConsoleSettings : ListenSettings {
  double view_fps = 10;        // each stream's frames a second, at most
  int view_width = 640;        // each stream's width, at most (pixels)
  int max_viewers = 4;         // streams and event feeds at once; the rest get 503
  double jog_rate_deg_s = 10;  // the table's rate while jogged
  std::string record_root;     // where /api/record/start makes sessions; empty: no recording
};

}  // namespace rgbt::op
