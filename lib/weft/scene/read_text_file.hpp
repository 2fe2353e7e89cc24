#pragma once
// The whole text of an input file, or an IoError that names it and what it was to be.
#include <string>

namespace weft::scene {

/// The bytes of `path`; IoError "PATH: cannot read WHAT: REASON" when it is a directory or cannot be read.
std::string read_text_file(const std::string& path, const std::string& what);

}  // namespace weft::scene
