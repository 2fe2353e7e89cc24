#include "weft/scene/read_text_file.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "weft/core/error.hpp"
#include "weft/core/input_file.hpp"

namespace weft::scene {

std::string read_text_file(const std::string& path, const std::string& what, std::uintmax_t max_bytes) {
  // stat() first: open() of a FIFO blocks until a writer comes, and /dev/zero never ends.
  check_input_file(path, what, max_bytes);
  std::ifstream file(path, std::ios::binary);
  if (!file) throw IoError(path + ": cannot read " + what + ": " + std::strerror(errno));
  std::ostringstream text;
  text << file.rdbuf();
  if (file.bad()) throw IoError(path + ": cannot read " + what + ": " + std::strerror(errno));
  return text.str();
}

}  // namespace weft::scene
