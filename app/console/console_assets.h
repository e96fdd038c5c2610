// The console's page, script and style, compiled in (cmake/embed_console_assets.cmake): the
// only files the console serves, each found by its exact path.
#pragma once

#include <span>
#include <string_view>

namespace rgbt::app {

struct ConsoleAsset {
  std::string_view path;  // "/" for index.html, else "/console.js", …
  std::string_view content_type;
  std::string_view bytes;
};

std::span<const ConsoleAsset> console_assets();

}  // namespace rgbt::app
