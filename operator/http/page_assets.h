// The operator's pages, scripts and styles, compiled in (cmake/embed_pages.cmake): the
// only files the console and the annotation workbench serve, each found by its exact path.
#pragma once

#include <span>
#include <string_view>

namespace rgbt::op {

struct PageAsset {
  std::string_view path;  // "/" for index.html, else "/console.js", …
  std::string_view content_type;
  std::string_view bytes;
};

std::span<const PageAsset> console_assets();    // operator/console/assets
std::span<const PageAsset> workbench_assets();  // operator/annotation/assets

}  // namespace rgbt::op
