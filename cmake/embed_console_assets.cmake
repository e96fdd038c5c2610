# Turns the console's pages, script and style into a C++ source holding their bytes, so the
# binary serves them without touching the file system. Run by app/CMakeLists.txt at build time:
#   cmake -DOUT=console_assets.cpp -DROOT=app/console/assets -DFILES="index.html;console.js" -P ...
set(entries "")
set(arrays "")
set(index 0)
foreach(name IN LISTS FILES)
  file(READ "${ROOT}/${name}" hex HEX)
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
    message(FATAL_ERROR "${name}: the console serves .html, .js and .css only")
  endif()
  set(path "/${name}")
  if(name STREQUAL "index.html")
    set(path "/")
  endif()
  string(APPEND entries
         "    {\"${path}\", \"${type}\", {reinterpret_cast<const char*>(asset_${index}), ${size}}},\n")
  math(EXPR index "${index} + 1")
endforeach()
file(WRITE "${OUT}.new" "// Generated at build time by cmake/embed_console_assets.cmake from app/console/assets.
#include \"app/console/console_assets.h\"

#include <array>

namespace rgbt::app {
namespace {
${arrays}
const std::array<ConsoleAsset, ${index}> assets = {{
${entries}}};
}  // namespace

std::span<const ConsoleAsset> console_assets() { return assets; }

}  // namespace rgbt::app
")
file(COPY_FILE "${OUT}.new" "${OUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUT}.new")
