// write_file_atomically: the whole content or the old file, never a part, and errors that name the path.
#include "weft/core/atomic_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "../support/files_and_tolerances.hpp"
#include "weft/core/error.hpp"

namespace weft {
namespace {

namespace fs = std::filesystem;

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(AtomicFile, ReplacesTheFileAndLeavesNoTemporary) {
  const std::string dir = test_support::fresh_temp_dir("weft_core");
  const std::string path = dir + "/a.json";
  write_file_atomically(path, "first\n");
  write_file_atomically(path, std::string("second\0with a nul\n", 18));
  EXPECT_EQ(read_all(path), std::string("second\0with a nul\n", 18));
  EXPECT_FALSE(fs::exists(path + ".tmp"));
}

TEST(AtomicFile, AMissingFolderIsAnIoErrorNamingTheTemporaryAndKeepsNothing) {
  const std::string dir = test_support::fresh_temp_dir("weft_core");
  const std::string path = dir + "/missing/a.json";
  try {
    write_file_atomically(path, "x");
    FAIL() << "no IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot write '" + path + ".tmp'"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir + "/missing"));
}

TEST(AtomicFile, ARenameOntoAFolderFailsAndKeepsTheFolder) {
  const std::string dir = test_support::fresh_temp_dir("weft_core");
  const std::string path = dir + "/taken";
  fs::create_directories(path + "/inside");
  EXPECT_THROW(write_file_atomically(path, "x"), IoError);
  EXPECT_TRUE(fs::is_directory(path + "/inside"));
  EXPECT_FALSE(fs::exists(path + ".tmp"));
}

}  // namespace
}  // namespace weft
