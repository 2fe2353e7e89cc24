#pragma once
// Output directories.
#include <string>

namespace weft::cache {

/// Creates `dir` and its missing parents; IoError "cannot create output directory 'dir': reason" on failure.
void ensure_directory(const std::string& dir);

}  // namespace weft::cache
