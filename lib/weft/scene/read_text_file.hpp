#pragma once
// The whole text of an input file, or an IoError that names it and what it was to be.
#include <cstdint>
#include <string>

namespace weft::scene {

/// Largest scene (or suite, farm work) file read, bytes: a scene is a few KiB, and a large vertex list in pins still
/// fits; parsing about 30 bytes of memory per byte of JSON, 32 MiB stays under 1 GiB.
inline constexpr std::uintmax_t kMaxTextFileBytes = std::uintmax_t{32} << 20;

/// The bytes of `path`; IoError "PATH: cannot read WHAT: REASON" when it is not a regular file (a directory, a FIFO,
/// a device), is larger than `max_bytes` or cannot be read.
std::string read_text_file(const std::string& path, const std::string& what,
                           std::uintmax_t max_bytes = kMaxTextFileBytes);

}  // namespace weft::scene
