#pragma once
// Input files are checked with stat() before they are opened: a FIFO, a device or a socket would block open() or
// never end, and a file past its size cap would exhaust memory before anything could name it.
#include <cstdint>
#include <string>

namespace weft {

/// Largest mesh or animation file read, bytes. assimp takes up to about 90 bytes of memory per byte of OBJ, so
/// this cap keeps an import under the memory of a farm node before any count in the file is known.
inline constexpr std::uintmax_t kMaxAssetFileBytes = std::uintmax_t{256} << 20;

/// Why `path` cannot be read as a WHAT of at most `max_bytes` bytes ("is a FIFO (named pipe); only regular files
/// are read", "No such file or directory", "it has 40 MiB, more than the 32 MiB weft reads for a scene"); empty when
/// it is a regular file (symbolic links followed) within the cap.
std::string input_file_problem(const std::string& path, const std::string& what, std::uintmax_t max_bytes);

/// Throws IoError "PATH: cannot read WHAT: REASON" unless `path` is a regular file (symbolic links followed) of at
/// most `max_bytes` bytes; REASON is input_file_problem's.
void check_input_file(const std::string& path, const std::string& what, std::uintmax_t max_bytes);

/// Throws IoError REASON (no path: callers prefix theirs) unless `path` is a regular file of at most
/// kMaxAssetFileBytes that opens for reading, before a library (assimp) whose own errors would not say why reads
/// it as a WHAT ("mesh", "skinned mesh"); REASON is input_file_problem's or the system's.
void check_readable(const std::string& path, const std::string& what);

}  // namespace weft
