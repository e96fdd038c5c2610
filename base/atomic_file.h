// Writes a file so that a reader sees either the old content or the whole new one, never a part.
#pragma once

#include <filesystem>
#include <string_view>

namespace rgbt::base {

// Writes to "<file>.tmp", flushes it to disk, then renames it over the file.
void write_file_atomically(const std::filesystem::path& file, std::string_view content);

}  // namespace rgbt::base
