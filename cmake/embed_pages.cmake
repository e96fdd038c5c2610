# Turns a page, its script and style (the console's, the annotation workbench's) into a C++
# source holding their bytes, so the binary serves them without touching the file system. Run by
# operator/CMakeLists.txt at build time, once per page; FUNCTION names the set's accessor, each file
# is served at /NAME (index.html at /):
#   cmake -DOUT=console_assets.cpp -DFUNCTION=console_assets
#         -DFILES="/src/operator/console/assets/index.html;/src/operator/console/assets/console.js" -P ...
set(entries "")
set(arrays "")
set(index 0)
foreach(file IN LISTS FILES)
  get_filename_component(name "${file}" NAME)
  file(READ "${file}" hex HEX)
  string(LENGTH "${hex}" hex_length)
  math(EXPR size "${hex_length} / 2")
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "0x\\1," bytes "${hex}")
  string(APPEND arrays "const unsigned char asset_${index}[] = {${bytes}};\n")
  if(name MATCHES "\\.html$")
    set(type "text/html; charset=utf-8")
  elseif(name MATCHES "\\.js$")
    set(type "text/javascript; charset=utf-8")
  elseif(name MATCHES "\\.css$")
    set(type "text/css; charset=utf-8")
  else()
    message(FATAL_ERROR "${name}: the operator's pages serve .html, .js and .css only")
  endif()
  set(path "/${name}")
  if(name STREQUAL "index.html")
    set(path "/")
  endif()
  string(APPEND entries
         "    {\"${path}\", \"${type}\", {reinterpret_cast<const char*>(asset_${index}), ${size}}},\n")
  math(EXPR index "${index} + 1")
endforeach()
file(WRITE "${OUT}.new" "// Generated at build time by cmake/embed_pages.cmake for ${FUNCTION}().
#include \"operator/http/page_assets.h\"

#include <array>

namespace rgbt::op {
namespace {
${arrays}
const std::array<PageAsset, ${index}> assets = {{
${entries}}};
}  // namespace

std::span<const PageAsset> ${FUNCTION}() { return assets; }

}  // namespace rgbt::op
")
file(COPY_FILE "${OUT}.new" "${OUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUT}.new")
