// The operator's pages, scripts and styles, compiled in (cmake/embed_console_assets.cmake): the
// only files the console and the annotation workbench serve, each found by its exact path.
#pragma once

#include <span>
#include <string_view>

namespace rgbt::app {

struct ConsoleAsset {
  std::string_view path;  // "/" for index.html, else "/console.js", …
  std::string_view content_type;
  std::string_view bytes;
};

std::span<const ConsoleAsset> console_assets();    // app/console/assets
std::span<const ConsoleAsset> workbench_assets();  // app/annotation/assets

}  // namespace rgbt::app
