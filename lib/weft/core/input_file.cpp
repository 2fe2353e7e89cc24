#include "weft/core/input_file.hpp"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "weft/core/error.hpp"
#include "weft/core/memory_limit.hpp"

namespace weft {

namespace {

// What a file that is not a regular one is, in words.
const char* kind_of(mode_t mode) {
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

}  // namespace

std::string input_file_problem(const std::string& path, const std::string& what, std::uintmax_t max_bytes) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return std::strerror(errno);
  // A directory keeps its old wording ("is a directory"); the rest say that only files are read.
  if (S_ISDIR(st.st_mode)) return "is a directory";
  if (!S_ISREG(st.st_mode)) return std::string("is ") + kind_of(st.st_mode) + "; only regular files are read";
  const auto size = static_cast<std::uintmax_t>(st.st_size);
  if (size > max_bytes) {
    return "it has " + format_bytes(static_cast<double>(size)) + ", more than the " +
           format_bytes(static_cast<double>(max_bytes)) + " weft reads for a " + what;
  }
  return "";
}

void check_input_file(const std::string& path, const std::string& what, std::uintmax_t max_bytes) {
  const std::string problem = input_file_problem(path, what, max_bytes);
  if (!problem.empty()) throw IoError(path + ": cannot read " + what + ": " + problem);
}

void check_readable(const std::string& path, const std::string& what) {
  // stat() before open(): a FIFO would block open(), and a device has no end.
  const std::string problem = input_file_problem(path, what, kMaxAssetFileBytes);
  if (!problem.empty()) throw IoError(problem);
  std::ifstream file(path, std::ios::binary);
  if (!file) throw IoError(std::strerror(errno));
}

}  // namespace weft
