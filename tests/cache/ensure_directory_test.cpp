#include "weft/cache/ensure_directory.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "temp_dir.hpp"
#include "weft/core/error.hpp"

namespace weft::cache {
namespace {

namespace fs = std::filesystem;

TEST(EnsureDirectory, CreatesMissingParentsAndAcceptsAnExistingFolder) {
  const std::string dir = testing::fresh_temp_dir() + "/a/b/obj";
  ensure_directory(dir);
  EXPECT_TRUE(fs::is_directory(dir));
  EXPECT_NO_THROW(ensure_directory(dir));
}

TEST(EnsureDirectory, PathUnderARegularFileIsAnIoError) {
  const std::string root = testing::fresh_temp_dir();
  std::ofstream(root + "/file") << "x\n";
  const std::string dir = root + "/file/out";
  try {
    ensure_directory(dir);
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot create output directory '" + dir + "': Not a directory");
  }
}

TEST(EnsureDirectory, ExistingRegularFileIsAnIoError) {
  const std::string dir = testing::fresh_temp_dir() + "/out";
  std::ofstream(dir) << "x\n";
  try {
    ensure_directory(dir);
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot create output directory '" + dir + "': Not a directory");
  }
}

}  // namespace
}  // namespace weft::cache
