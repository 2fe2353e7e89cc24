// Hdf5Reader::triangles on damaged triangle data: an index outside the cloth or a repeated vertex is an IoError.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <string>

#include "../support/files_and_tolerances.hpp"
#include "weft/cache/hdf5_reader.hpp"
#include "weft/cache/hdf5_writer.hpp"
#include "weft/core/error.hpp"

namespace weft::cache {
namespace {

// A cache of one 4-vertex cloth whose two triangles are then overwritten in the file with `damaged`.
std::string cache_with_triangles(const Tris& damaged) {
  const std::string path = test_support::fresh_temp_dir("weft_cache_triangles") + "/cache.h5";
  { Hdf5Writer writer(path, {ClothTopology{"sheet", 4, {{0, 1, 2}, {0, 2, 3}}}}, 24.0); }
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  const hid_t dataset = H5Dopen2(file, "/cloths/sheet/triangles", H5P_DEFAULT);
  EXPECT_GE(H5Dwrite(dataset, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, damaged.data()), 0);
  H5Dclose(dataset);
  H5Fclose(file);
  return path;
}

std::string triangles_error(const std::string& path) {
  const Hdf5Reader reader(path);
  try {
    reader.triangles(0);
  } catch (const IoError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an IoError";
  return "";
}

TEST(Hdf5ReaderTriangles, IntactTrianglesReadBack) {
  const std::string path = cache_with_triangles({{0, 1, 2}, {0, 2, 3}});
  EXPECT_EQ(Hdf5Reader(path).triangles(0), (Tris{{0, 1, 2}, {0, 2, 3}}));
}

TEST(Hdf5ReaderTriangles, OutOfRangeOrRepeatedVerticesAreDamage) {
  const std::string expected = "' is damaged: /cloths/sheet/triangles: triangle 1 is ";
  const std::string path_high = cache_with_triangles({{0, 1, 2}, {0, 2, 4}});
  EXPECT_EQ(triangles_error(path_high),
            "cache '" + path_high + expected + "(0 2 4), expected 3 distinct vertices in 0..3");
  const std::string path_negative = cache_with_triangles({{0, 1, 2}, {-1, 2, 3}});
  EXPECT_EQ(triangles_error(path_negative),
            "cache '" + path_negative + expected + "(-1 2 3), expected 3 distinct vertices in 0..3");
  const std::string path_repeated = cache_with_triangles({{0, 1, 2}, {0, 0, 0}});
  EXPECT_EQ(triangles_error(path_repeated),
            "cache '" + path_repeated + expected + "(0 0 0), expected 3 distinct vertices in 0..3");
}

}  // namespace
}  // namespace weft::cache
