#include "weft/scene/read_text_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "weft/core/error.hpp"

namespace weft::scene {

std::string read_text_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw IoError(path + ": cannot read " + what + ": is a directory");
  std::ifstream file(path, std::ios::binary);
  if (!file) throw IoError(path + ": cannot read " + what + ": " + std::strerror(errno));
  std::ostringstream text;
  text << file.rdbuf();
  if (file.bad()) throw IoError(path + ": cannot read " + what + ": " + std::strerror(errno));
  return text.str();
}

}  // namespace weft::scene
