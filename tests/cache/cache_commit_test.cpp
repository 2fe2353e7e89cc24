// Issue 25: the cache's commit protocol. A frame counts once the root attribute frame_count says so; a cache left
// open by a killed run is copied on resume (its complete frames only), a closed one is appended to in place; kept
// frames are read back (checksums) before a resume goes on; format 1 caches still read.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "temp_dir.hpp"
#include "weft/cache/cache_copy.hpp"
#include "weft/cache/hdf5_reader.hpp"
#include "weft/cache/hdf5_writer.hpp"
#include "weft/core/error.hpp"

namespace weft::cache {
namespace {

std::vector<ClothTopology> one_cloth() { return {ClothTopology{"sheet", 3, {{0, 1, 2}}}}; }

// Positions of frame index `k`: distinct per frame, exact in binary (tests compare with ==).
Vec3s positions_at(int k) { return {Vec3(k, 0, 0), Vec3(k, 1, 0), Vec3(k, 0, 0.5)}; }

void write_frame(Hdf5Writer& w, int k) {
  w.write_stats({{"substeps", 10.0 + k}});
  const Vec3s x = positions_at(k);
  w.write_frame(k + 1, k * 0.25, {&x});
}

void expect_frames(const std::string& path, int count) {
  const Hdf5Reader r(path);
  ASSERT_EQ(r.frame_count(), count);
  ASSERT_EQ(r.frames().size(), static_cast<std::size_t>(count));
  const std::vector<double> substeps = r.stat("substeps");
  for (int k = 0; k < count; ++k) {
    EXPECT_EQ(r.frames()[static_cast<std::size_t>(k)], k + 1);
    EXPECT_TRUE(r.positions(0, k) == positions_at(k)) << "frame index " << k;
    EXPECT_EQ(substeps[static_cast<std::size_t>(k)], 10.0 + k);
  }
}

// A cache of `frames` complete frames whose writer died inside the next frame: its rows written and flushed, the
// commit not (the test seam throws where a kill would strike), the file never closed cleanly.
std::string killed_cache(const std::string& dir, int frames) {
  const std::string path = dir + "/cache.h5";
  Hdf5Writer w(path, one_cloth(), 24.0);
  for (int k = 0; k < frames; ++k) write_frame(w, k);
  w.set_before_commit([](int) { throw std::runtime_error("killed"); });
  EXPECT_THROW(write_frame(w, frames), std::runtime_error);
  return path;
}

TEST(CacheCommit, AFrameKilledBeforeItsCommitIsNotCountedAndAResumeCopiesTheCompleteOnes) {
  const std::string path = killed_cache(testing::fresh_temp_dir(), 3);
  {
    const Hdf5Reader r(path);
    EXPECT_EQ(r.frame_count(), 3);
    EXPECT_EQ(r.incomplete_rows(), 1);  // frame 4's rows are on disk, uncounted
    EXPECT_FALSE(r.is_closed());
  }
  expect_frames(path, 3);
  {
    Hdf5Writer w = Hdf5Writer::reopen(path, one_cloth(), 2);
    EXPECT_TRUE(w.is_rebuilt());
    write_frame(w, 2);
    write_frame(w, 3);
  }
  expect_frames(path, 4);
  const Hdf5Reader r(path);
  EXPECT_TRUE(r.is_closed());
  EXPECT_EQ(r.incomplete_rows(), 0);
  EXPECT_FALSE(std::ifstream(path + ".rebuild").good());
}

TEST(CacheCommit, AClosedCacheIsAppendedToInPlaceAndCutToItsFramesOnClose) {
  const std::string path = testing::fresh_temp_dir() + "/cache.h5";
  {
    Hdf5Writer w(path, one_cloth(), 24.0);
    for (int k = 0; k < 4; ++k) write_frame(w, k);
  }
  {
    Hdf5Writer w = Hdf5Writer::reopen(path, one_cloth(), 2);  // a checkpoint at the second frame
    EXPECT_FALSE(w.is_rebuilt());
    const Hdf5Reader during(path);
    EXPECT_EQ(during.frame_count(), 2);
    EXPECT_FALSE(during.is_closed());
    write_frame(w, 2);
  }
  expect_frames(path, 3);
  EXPECT_EQ(Hdf5Reader(path).incomplete_rows(), 0);
}

// Overwrites `count` bytes at the first occurrence of frame index `k`'s positions in the file.
void damage_positions(const std::string& path, int k) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const Vec3s x = positions_at(k);
  const std::string needle(reinterpret_cast<const char*>(x.data()), sizeof(Vec3) * x.size());
  const auto at = bytes.find(needle);
  ASSERT_NE(at, std::string::npos);
  f.seekp(static_cast<std::streamoff>(at + 8));
  f.write("\x5a\x5a\x5a\x5a", 4);
}

TEST(CacheCommit, AResumeReadsBackEveryKeptFrameAndRefusesADamagedOne) {
  const std::string dir = testing::fresh_temp_dir();
  const std::string path = dir + "/cache.h5";
  {
    Hdf5Writer w(path, one_cloth(), 24.0);
    for (int k = 0; k < 4; ++k) write_frame(w, k);
  }
  damage_positions(path, 1);
  try {
    Hdf5Writer::reopen(path, one_cloth(), 3);
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("cache '" + path + "' is damaged at frame 2: "), std::string::npos)
        << e.what();
  }
  // Keeping only the frame before it is fine.
  Hdf5Writer w = Hdf5Writer::reopen(path, one_cloth(), 1);
  EXPECT_EQ(w.frame_count(), 1);
}

TEST(CacheCommit, AFormatOneCacheReadsByItsFramesLengthAndIsCopiedToFormatTwoOnResume) {
  const std::string path = testing::fresh_temp_dir() + "/cache.h5";
  {
    Hdf5Writer w(path, one_cloth(), 24.0);
    for (int k = 0; k < 3; ++k) write_frame(w, k);
  }
  {
    // What weft 0.x wrote: format_version 1, no frame_count or is_writing.
    const hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    const int one = 1;
    const hid_t version = H5Aopen(file, "format_version", H5P_DEFAULT);
    EXPECT_GE(H5Awrite(version, H5T_NATIVE_INT, &one), 0);
    H5Aclose(version);
    EXPECT_GE(H5Adelete(file, kFrameCountAttribute), 0);
    EXPECT_GE(H5Adelete(file, kIsWritingAttribute), 0);
    H5Fclose(file);
  }
  {
    const Hdf5Reader r(path);
    EXPECT_EQ(r.format_version(), 1);
    EXPECT_FALSE(r.is_closed());  // format 1 does not say
  }
  expect_frames(path, 3);
  {
    Hdf5Writer w = Hdf5Writer::reopen(path, one_cloth(), 3);
    EXPECT_TRUE(w.is_rebuilt());
    write_frame(w, 3);
  }
  expect_frames(path, 4);
  EXPECT_EQ(Hdf5Reader(path).format_version(), 2);
}

TEST(CacheCommit, VerifyFramesNamesTheFirstDamagedFrame) {
  const std::string path = testing::fresh_temp_dir() + "/cache.h5";
  {
    Hdf5Writer w(path, one_cloth(), 24.0);
    for (int k = 0; k < 4; ++k) write_frame(w, k);
  }
  damage_positions(path, 2);
  const Hdf5Reader r(path);
  EXPECT_NO_THROW(verify_frames(r, {0, 1, 3}));
  try {
    verify_frames(r, first_indices(4));
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("is damaged at frame 3: "), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace weft::cache
