// Hdf5Writer and Hdf5Reader together: round trips, the documented layout, and reads while a run is going on.
#include <gtest/gtest.h>
#include <hdf5.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "temp_dir.hpp"
#include "weft/cache/hdf5_reader.hpp"
#include "weft/cache/hdf5_writer.hpp"
#include "weft/core/check.hpp"
#include "weft/core/error.hpp"

namespace weft::cache {
namespace {

namespace fs = std::filesystem;

// Round trips must be bit-exact: HDF5 stores float64 as IEEE binary64 unchanged (tolerance 0, not a margin).
std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

void expect_bitwise_equal(const Vec3s& expected, const Vec3s& actual) {
  ASSERT_EQ(expected.size(), actual.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    for (int d = 0; d < 3; ++d) EXPECT_EQ(bits(expected[i][d]), bits(actual[i][d])) << "vertex " << i << " dim " << d;
  }
}

// Two cloths, deliberately not in alphabetical order, so the test sees the run's order kept.
std::vector<ClothTopology> two_cloths() {
  return {ClothTopology{"shirt", 4, {{0, 1, 2}, {0, 2, 3}}}, ClothTopology{"cape", 3, {{0, 1, 2}}}};
}

// Positions of cloth `c` at frame index `k`, with values that need all 64 bits (and a -0 and a subnormal).
Vec3s positions_of(int c, int k, int vertex_count) {
  Vec3s x(static_cast<std::size_t>(vertex_count));
  for (int i = 0; i < vertex_count; ++i) {
    x[static_cast<std::size_t>(i)] =
        Vec3(std::sin(1.0 + i + 10.0 * k + 100.0 * c), std::exp(-0.1 * i) / 3.0, 1e-3 * std::sqrt(2.0 + k));
  }
  x[0].y() = -0.0;
  x[0].z() = std::numeric_limits<double>::denorm_min();
  return x;
}

void write_frame_k(Hdf5Writer& writer, int k) {
  const Vec3s a = positions_of(0, k, 4);
  const Vec3s b = positions_of(1, k, 3);
  writer.write_frame(k + 1, k / 24.0, {&a, &b});
}

void expect_frames(const Hdf5Reader& reader, int count) {
  ASSERT_EQ(reader.frame_count(), count);
  const std::vector<int> frames = reader.frames();
  const std::vector<double> times = reader.times();
  ASSERT_EQ(frames.size(), static_cast<std::size_t>(count));
  ASSERT_EQ(times.size(), static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    EXPECT_EQ(frames[static_cast<std::size_t>(k)], k + 1);
    EXPECT_EQ(bits(times[static_cast<std::size_t>(k)]), bits(k / 24.0));
    expect_bitwise_equal(positions_of(0, k, 4), reader.positions(0, k));
    expect_bitwise_equal(positions_of(1, k, 3), reader.positions(1, k));
  }
}

std::string run_command(const std::string& command) {
  std::string output;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return output;
  char buffer[4096];
  std::size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) output.append(buffer, n);
  ::pclose(pipe);
  return output;
}

TEST(Hdf5Cache, RoundTripsTwoClothsOverThreeFramesBitwise) {
  const std::string path = testing::fresh_temp_dir() + "/cache.h5";
  {
    Hdf5Writer writer(path, two_cloths(), 24.0);
    for (int k = 0; k < 3; ++k) write_frame_k(writer, k);
    EXPECT_EQ(writer.frame_count(), 3);
  }
  const Hdf5Reader reader(path);
  EXPECT_EQ(reader.format_version(), 2);
  EXPECT_TRUE(reader.is_closed());
  EXPECT_EQ(reader.incomplete_rows(), 0);
  EXPECT_EQ(bits(reader.fps()), bits(24.0));
  EXPECT_EQ(reader.cloth_names(), (std::vector<std::string>{"shirt", "cape"}));
  EXPECT_EQ(reader.cloth_index("cape"), 1);
  EXPECT_EQ(reader.cloth_index("trousers"), -1);
  EXPECT_EQ(reader.vertex_count(0), 4);
  EXPECT_EQ(reader.vertex_count(1), 3);
  EXPECT_EQ(reader.triangles(0), (Tris{{0, 1, 2}, {0, 2, 3}}));
  EXPECT_EQ(reader.triangles(1), (Tris{{0, 1, 2}}));
  EXPECT_TRUE(reader.stat_names().empty());
  expect_frames(reader, 3);
}

TEST(Hdf5Cache, RoundTripsStatisticsColumnsInTheirOrder) {
  const std::string path = testing::fresh_temp_dir() + "/cache.h5";
  {
    Hdf5Writer writer(path, two_cloths(), 30.0);
    for (int k = 0; k < 3; ++k) {
      writer.write_stats({{"substeps", 10.0 + k}, {"max_strain", 0.1 / (k + 1)}});
      write_frame_k(writer, k);
    }
  }
  const Hdf5Reader reader(path);
  EXPECT_EQ(reader.stat_names(), (std::vector<std::string>{"substeps", "max_strain"}));
  const std::vector<double> substeps = reader.stat("substeps");
  const std::vector<double> strain = reader.stat("max_strain");
  ASSERT_EQ(substeps.size(), 3u);
  ASSERT_EQ(strain.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(bits(substeps[static_cast<std::size_t>(k)]), bits(10.0 + k));
    EXPECT_EQ(bits(strain[static_cast<std::size_t>(k)]), bits(0.1 / (k + 1)));
  }
  try {
    reader.stat("wall_seconds");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no statistic 'wall_seconds' (it has: substeps, max_strain)"),
              std::string::npos)
        << e.what();
  }
}

TEST(Hdf5Cache, StatisticsMisuseIsAProgrammingError) {
  const std::string dir = testing::fresh_temp_dir();
  {
    // Columns are named before the first frame; naming them after it would misalign the rows.
    Hdf5Writer writer(dir + "/late.h5", two_cloths(), 24.0);
    write_frame_k(writer, 0);
    EXPECT_THROW(writer.write_stats({{"substeps", 1.0}}), InternalError);
  }
  {
    Hdf5Writer writer(dir + "/order.h5", two_cloths(), 24.0);
    writer.write_stats({{"a", 1.0}, {"b", 2.0}});
    EXPECT_THROW(writer.write_stats({{"a", 1.0}, {"b", 2.0}}), InternalError);  // two rows for one frame
    write_frame_k(writer, 0);
    EXPECT_THROW(writer.write_stats({{"b", 2.0}, {"a", 1.0}}), InternalError);  // columns reordered
    EXPECT_THROW(write_frame_k(writer, 1), InternalError);                      // a frame without its row
  }
}

TEST(Hdf5Cache, EmptyRunIsAValidCacheOfZeroFrames) {
  const std::string path = testing::fresh_temp_dir() + "/cache.h5";
  Hdf5Writer writer(path, two_cloths(), 24.0);
  const Hdf5Reader reader(path);
  EXPECT_EQ(reader.frame_count(), 0);
  EXPECT_TRUE(reader.frames().empty());
  EXPECT_EQ(reader.cloth_names().size(), 2u);
}

TEST(Hdf5Cache, H5dumpShowsTheDocumentedDatasets) {
  if (!fs::exists("/usr/bin/h5dump")) GTEST_SKIP() << "/usr/bin/h5dump not installed (Debian package hdf5-tools)";
  const std::string path = testing::fresh_temp_dir() + "/cache.h5";
  {
    Hdf5Writer writer(path, two_cloths(), 24.0);
    for (int k = 0; k < 3; ++k) write_frame_k(writer, k);
  }
  const std::string header = run_command("/usr/bin/h5dump -H -p '" + path + "' 2>&1");
  for (const char* expected :
       {"ATTRIBUTE \"format\"", "ATTRIBUTE \"format_version\"", "ATTRIBUTE \"fps\"", "DATASET \"frames\"",
        "DATASPACE  SIMPLE { ( 3 ) / ( H5S_UNLIMITED ) }", "DATASET \"times\"", "GROUP \"cloths\"", "GROUP \"shirt\"",
        "GROUP \"cape\"", "DATASET \"triangles\"", "DATASPACE  SIMPLE { ( 2, 3 ) / ( 2, 3 ) }", "DATASET \"positions\"",
        "DATASPACE  SIMPLE { ( 3, 4, 3 ) / ( H5S_UNLIMITED, 4, 3 ) }", "CHUNKED ( 1, 4, 3 )", "H5T_IEEE_F64LE",
        "H5T_STD_I32LE"}) {
    EXPECT_NE(header.find(expected), std::string::npos) << "missing: " << expected << "\n" << header;
  }
  const std::string attribute = run_command("/usr/bin/h5dump -a /format '" + path + "' 2>&1");
  EXPECT_NE(attribute.find("\"weft-cache\""), std::string::npos) << attribute;
}

TEST(Hdf5Cache, IsReadableAfterEachFrameWhileTheWriterIsOpen) {
  const std::string path = testing::fresh_temp_dir() + "/cache.h5";
  Hdf5Writer writer(path, two_cloths(), 24.0);
  for (int k = 0; k < 3; ++k) {
    write_frame_k(writer, k);
    const Hdf5Reader reader(path);
    expect_frames(reader, k + 1);
  }
}

TEST(Hdf5Cache, OtherProcessesReadTheFlushedFramesWhileTheWriterIsOpen) {
  if (!fs::exists("/usr/bin/h5dump")) GTEST_SKIP() << "/usr/bin/h5dump not installed (Debian package hdf5-tools)";
  const std::string path = testing::fresh_temp_dir() + "/cache.h5";
  Hdf5Writer writer(path, two_cloths(), 24.0);
  write_frame_k(writer, 0);
  write_frame_k(writer, 1);
  // Another process sees what is on disk; the writer must hold no file lock that would keep it out.
  const std::string dump = run_command("env -u HDF5_USE_FILE_LOCKING /usr/bin/h5dump -d /frames '" + path + "' 2>&1");
  EXPECT_NE(dump.find("DATASPACE  SIMPLE { ( 2 ) / ( H5S_UNLIMITED ) }"), std::string::npos) << dump;
  EXPECT_NE(dump.find("(0): 1, 2"), std::string::npos) << dump;
}

TEST(Hdf5Cache, CopyTakenAfterFrameTwoOfThreeHoldsTwoCompleteFrames) {
  // The copy sees only what write_frame has put on disk, unlike a reader in the writer's process.
  const std::string dir = testing::fresh_temp_dir();
  const std::string path = dir + "/cache.h5";
  const std::string copy = dir + "/copy.h5";
  Hdf5Writer writer(path, two_cloths(), 24.0);
  write_frame_k(writer, 0);
  write_frame_k(writer, 1);
  fs::copy_file(path, copy);
  write_frame_k(writer, 2);
  const Hdf5Reader reader(copy);
  expect_frames(reader, 2);
}

TEST(Hdf5Cache, KilledRunLeavesItsCompletedFramesReadable) {
  const std::string path = testing::fresh_temp_dir() + "/cache.h5";
  const pid_t child = ::fork();
  ASSERT_NE(child, -1);
  if (child == 0) {
    // The child writes two frames and dies by SIGKILL with the writer open: no destructor, no close.
    try {
      Hdf5Writer writer(path, two_cloths(), 24.0);
      write_frame_k(writer, 0);
      write_frame_k(writer, 1);
      ::raise(SIGKILL);
    } catch (...) {
    }
    ::_exit(1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "child status " << status;
  const Hdf5Reader reader(path);
  expect_frames(reader, 2);
}

TEST(Hdf5Cache, UnwritablePathIsAnIoErrorNamingThePath) {
  const std::string dir = testing::fresh_temp_dir();
  std::ofstream(dir + "/file") << "a regular file, not a folder\n";
  const std::string path = dir + "/file/cache.h5";
  try {
    Hdf5Writer writer(path, two_cloths(), 24.0);
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot create cache '" + path + "': Not a directory");
  }
}

TEST(Hdf5Cache, BadClothNamesAreInputErrors) {
  const std::string path = testing::fresh_temp_dir() + "/cache.h5";
  EXPECT_THROW(Hdf5Writer(path, {ClothTopology{"a/b", 3, {{0, 1, 2}}}}, 24.0), InputError);
  EXPECT_THROW(Hdf5Writer(path, {ClothTopology{"", 3, {{0, 1, 2}}}}, 24.0), InputError);
  EXPECT_THROW(Hdf5Writer(path, {ClothTopology{"a", 3, {{0, 1, 2}}}, ClothTopology{"a", 3, {{0, 1, 2}}}}, 24.0),
               InputError);
}

TEST(Hdf5Cache, WrongVertexCountIsAProgrammingError) {
  const std::string path = testing::fresh_temp_dir() + "/cache.h5";
  Hdf5Writer writer(path, two_cloths(), 24.0);
  const Vec3s a = positions_of(0, 0, 4);
  const Vec3s b = positions_of(1, 0, 2);
  EXPECT_THROW(writer.write_frame(1, 0.0, {&a, &b}), InternalError);
  EXPECT_THROW(writer.write_frame(1, 0.0, {&a}), InternalError);
}

TEST(Hdf5Cache, CloseReportsNoErrorAndIsIdempotent) {
  const std::string path = testing::fresh_temp_dir() + "/cache.h5";
  Hdf5Writer writer(path, two_cloths(), 24.0);
  write_frame_k(writer, 0);
  EXPECT_NO_THROW(writer.close());
  EXPECT_NO_THROW(writer.close());
  expect_frames(Hdf5Reader(path), 1);
}

// --- reader errors ---

void expect_open_error(const std::string& path, const std::string& message) {
  try {
    Hdf5Reader reader(path);
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), message);
  }
}

TEST(Hdf5Reader, MissingFileIsAnIoError) {
  const std::string path = testing::fresh_temp_dir() + "/none.h5";
  expect_open_error(path, "cannot open cache '" + path + "': no such file");
}

TEST(Hdf5Reader, NonHdf5FileIsAnIoError) {
  const std::string path = testing::fresh_temp_dir() + "/cache.h5";
  std::ofstream(path) << "v 0 0 0\n";
  expect_open_error(path, "cannot open cache '" + path + "': not an HDF5 file");
}

// An HDF5 file whose root attribute `format` is `format` (none if empty), with format_version `version`.
void write_foreign_hdf5(const std::string& path, const std::string& format, int version) {
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const hid_t scalar = H5Screate(H5S_SCALAR);
  if (!format.empty()) {
    const hid_t type = H5Tcopy(H5T_C_S1);
    H5Tset_size(type, format.size());  // fixed length, as other tools write it
    const hid_t attribute = H5Acreate2(file, "format", type, scalar, H5P_DEFAULT, H5P_DEFAULT);
    H5Awrite(attribute, type, format.data());
    H5Aclose(attribute);
    H5Tclose(type);
  }
  const hid_t attribute = H5Acreate2(file, "format_version", H5T_STD_I32LE, scalar, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(attribute, H5T_NATIVE_INT, &version);
  H5Aclose(attribute);
  const double fps = 24.0;
  const hid_t fps_attribute = H5Acreate2(file, "fps", H5T_IEEE_F64LE, scalar, H5P_DEFAULT, H5P_DEFAULT);
  H5Awrite(fps_attribute, H5T_NATIVE_DOUBLE, &fps);
  H5Aclose(fps_attribute);
  H5Sclose(scalar);
  H5Fclose(file);
}

TEST(Hdf5Reader, Hdf5FileWithoutTheFormatAttributeIsAnIoError) {
  const std::string path = testing::fresh_temp_dir() + "/other.h5";
  write_foreign_hdf5(path, "", 1);
  expect_open_error(path, "cannot open cache '" + path + "': not a weft cache (no root attribute 'format')");
}

TEST(Hdf5Reader, Hdf5FileOfAnotherFormatIsAnIoError) {
  const std::string path = testing::fresh_temp_dir() + "/other.h5";
  write_foreign_hdf5(path, "alembic", 1);
  expect_open_error(path, "cannot open cache '" + path +
                              "': not a weft cache (root attribute 'format' is 'alembic', expected 'weft-cache')");
}

TEST(Hdf5Reader, NewerFormatVersionIsAnIoError) {
  const std::string path = testing::fresh_temp_dir() + "/newer.h5";
  write_foreign_hdf5(path, "weft-cache", 3);
  expect_open_error(path,
                    "cannot open cache '" + path + "': format_version 3 is not supported (this weft reads 1 to 2)");
}

TEST(Hdf5Reader, WeftCacheMissingItsDatasetsIsDamaged) {
  // A fixed-length format string is accepted too; the missing /frames is then reported as damage.
  const std::string path = testing::fresh_temp_dir() + "/bare.h5";
  write_foreign_hdf5(path, "weft-cache", 1);
  expect_open_error(path, "cache '" + path + "' is damaged: no dataset /frames");
}

// --- storage settings that h5dump does not show ---

TEST(Hdf5Cache, PositionsChunkIsOneFrameAndRootAttributesHaveTheDocumentedTypes) {
  const std::string path = testing::fresh_temp_dir() + "/cache.h5";
  { Hdf5Writer writer(path, two_cloths(), 24.0); }
  const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  const hid_t positions = H5Dopen2(file, "/cloths/shirt/positions", H5P_DEFAULT);
  ASSERT_GE(positions, 0);
  const hid_t dcpl = H5Dget_create_plist(positions);
  hsize_t chunk[3] = {0, 0, 0};
  EXPECT_EQ(H5Pget_chunk(dcpl, 3, chunk), 3);
  EXPECT_EQ(chunk[0], 1u);
  EXPECT_EQ(chunk[1], 4u);
  EXPECT_EQ(chunk[2], 3u);
  // Uncompressed (see the measurement in hdf5_writer.cpp), with a Fletcher-32 checksum per chunk only.
  ASSERT_EQ(H5Pget_nfilters(dcpl), 1);
  unsigned flags = 0;
  size_t values = 0;
  EXPECT_EQ(H5Pget_filter2(dcpl, 0, &flags, &values, nullptr, 0, nullptr, nullptr), H5Z_FILTER_FLETCHER32);

  const hid_t format = H5Aopen(file, "format", H5P_DEFAULT);
  const hid_t format_type = H5Aget_type(format);
  EXPECT_EQ(H5Tget_class(format_type), H5T_STRING);
  EXPECT_GT(H5Tis_variable_str(format_type), 0);
  EXPECT_EQ(H5Tget_cset(format_type), H5T_CSET_UTF8);
  const hid_t fps = H5Aopen(file, "fps", H5P_DEFAULT);
  const hid_t fps_type = H5Aget_type(fps);
  EXPECT_GT(H5Tequal(fps_type, H5T_IEEE_F64LE), 0);
  H5Tclose(fps_type);
  H5Aclose(fps);
  H5Tclose(format_type);
  H5Aclose(format);
  H5Pclose(dcpl);
  H5Dclose(positions);
  H5Fclose(file);
}

}  // namespace
}  // namespace weft::cache
