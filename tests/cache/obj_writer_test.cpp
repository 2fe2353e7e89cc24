#include "weft/cache/obj_writer.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "temp_dir.hpp"
#include "weft/core/error.hpp"

namespace weft::cache {
namespace {

namespace fs = std::filesystem;
using testing::read_all;

TEST(ObjWriter, WritesTwoTrianglesExactly) {
  const std::string path = testing::fresh_temp_dir() + "/quad.obj";
  // %.9g: nine significant digits, exponent form below 1e-4 or from 1e9, trailing zeros dropped.
  const Vec3s x = {Vec3(0.0, 0.0, 0.0), Vec3(1.0, 0.1, -0.0), Vec3(1.0 / 3.0, 1234567.891, -2.5e-10),
                   Vec3(-1.0, 12345678912.0, 0.000123456789)};
  write_obj(path, x, {{0, 1, 2}, {0, 2, 3}});
  EXPECT_EQ(read_all(path),
            "v 0 0 0\n"
            "v 1 0.1 -0\n"
            "v 0.333333333 1234567.89 -2.5e-10\n"
            "v -1 1.23456789e+10 0.000123456789\n"
            "f 1 2 3\n"
            "f 1 3 4\n");
  EXPECT_FALSE(fs::exists(path + ".tmp"));
}

TEST(ObjWriter, ReplacesAnExistingFileWhole) {
  const std::string path = testing::fresh_temp_dir() + "/tri.obj";
  std::ofstream(path) << "a longer old file that must not leave a tail behind\n";
  write_obj(path, {Vec3(1, 2, 3), Vec3(4, 5, 6), Vec3(7, 8, 9)}, {{0, 1, 2}});
  EXPECT_EQ(read_all(path), "v 1 2 3\nv 4 5 6\nv 7 8 9\nf 1 2 3\n");
}

TEST(ObjWriter, UnwritablePathIsAnIoErrorAndLeavesNoFile) {
  const std::string dir = testing::fresh_temp_dir();
  const std::string path = dir + "/missing/tri.obj";
  try {
    write_obj(path, {Vec3(1, 2, 3), Vec3(4, 5, 6), Vec3(7, 8, 9)}, {{0, 1, 2}});
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write '" + path + ".tmp': No such file or directory");
  }
  EXPECT_FALSE(fs::exists(path));
}

TEST(ObjWriter, FailedRenameKeepsTheOldFile) {
  // A directory in the way of the rename: the old content stays, and the temporary file is removed.
  const std::string dir = testing::fresh_temp_dir();
  const std::string path = dir + "/busy.obj";
  fs::create_directories(path + "/inside");
  EXPECT_THROW(write_obj(path, {Vec3(1, 2, 3)}, {}), IoError);
  EXPECT_TRUE(fs::is_directory(path + "/inside"));
  EXPECT_FALSE(fs::exists(path + ".tmp"));
}

TEST(ObjFramePath, PadsTheFrameToFourDigits) {
  EXPECT_EQ(obj_frame_path("out", "shirt", 7), "out/obj/shirt.0007.obj");
  EXPECT_EQ(obj_frame_path("out/", "shirt", 0), "out/obj/shirt.0000.obj");
  EXPECT_EQ(obj_frame_path("/tmp/run", "cape", 1234), "/tmp/run/obj/cape.1234.obj");
  EXPECT_EQ(obj_frame_path("out", "cape", 12345), "out/obj/cape.12345.obj");  // wider frames are not cut
}

}  // namespace
}  // namespace weft::cache
