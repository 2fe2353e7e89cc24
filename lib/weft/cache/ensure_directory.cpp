#include "weft/cache/ensure_directory.hpp"

#include <filesystem>
#include <system_error>

#include "weft/core/error.hpp"

namespace weft::cache {

void ensure_directory(const std::string& dir) {
  // An existing folder is fine; an existing regular file at `dir` is reported as "Not a directory".
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError("cannot create output directory '" + dir + "': " + ec.message());
}

}  // namespace weft::cache
