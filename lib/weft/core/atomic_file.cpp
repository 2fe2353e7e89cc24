#include "weft/core/atomic_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "weft/core/error.hpp"

namespace weft {

void write_file_atomically(const std::string& path, const std::string& content) {
  // rename() replaces `path` in one step, so readers and killed runs see the old file or the new one. There is no
  // fsync: the aim is surviving a killed process, not a power cut, and a sync per frame would cost milliseconds.
  const std::string tmp = path + ".tmp";
  std::FILE* f = std::fopen(tmp.c_str(), "wb");
  if (f == nullptr) throw IoError("cannot write '" + tmp + "': " + std::strerror(errno));
  const bool is_written = std::fwrite(content.data(), 1, content.size(), f) == content.size();
  const int write_errno = errno;
  const bool is_closed = std::fclose(f) == 0;
  const int close_errno = errno;
  if (!is_written || !is_closed) {
    std::remove(tmp.c_str());
    throw IoError("cannot write '" + tmp + "': " + std::strerror(is_written ? close_errno : write_errno));
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int rename_errno = errno;
    std::remove(tmp.c_str());
    throw IoError("cannot rename '" + tmp + "' to '" + path + "': " + std::strerror(rename_errno));
  }
}

}  // namespace weft
