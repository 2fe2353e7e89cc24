#pragma once
// Whole-file writes that a killed process never leaves half done.
#include <string>

namespace weft {

/// Writes `content` to `path + ".tmp"`, then renames it over `path`. Throws IoError naming the failing path.
void write_file_atomically(const std::string& path, const std::string& content);

}  // namespace weft
