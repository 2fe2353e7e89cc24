// check_readable: the reason an asset cannot be read, for messages that assimp alone would leave vague.
#include "weft/core/input_file.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include "../support/files_and_tolerances.hpp"
#include "weft/core/error.hpp"

namespace weft {
namespace {

std::string reason(const std::string& path) {
  try {
    check_readable(path, "mesh");
  } catch (const IoError& e) {
    return e.what();
  }
  return "";
}

TEST(InputFile, CheckReadableSaysWhyAnAssetCannotBeRead) {
  const std::string dir = test_support::fresh_temp_dir("weft_core");
  test_support::write_file(dir + "/a.obj", "v 0 0 0\n");
  EXPECT_EQ(reason(dir + "/a.obj"), "");
  EXPECT_EQ(reason(dir), "is a directory");
  EXPECT_EQ(reason(dir + "/missing.obj"), "No such file or directory");
  // A FIFO is refused before open(), which would block until a writer came. The test holds a writer (O_RDWR does
  // not block on Linux) so that a regression fails here instead of hanging.
  const std::string fifo = dir + "/pipe.obj";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const int writer = ::open(fifo.c_str(), O_RDWR);
  ASSERT_GE(writer, 0);
  EXPECT_EQ(reason(fifo), "is a FIFO (named pipe); only regular files are read");
  ::close(writer);
}

}  // namespace
}  // namespace weft
