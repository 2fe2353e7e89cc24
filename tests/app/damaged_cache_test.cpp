// Issue 25, item 4: a resume reads back every frame it keeps, and export reads every frame it exports before it
// writes a file, so a damaged cache is exit 3 naming the frame and loses nothing more. diff and export say when
// they leave out a killed run's unfinished frame.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "cli_util.hpp"
#include "weft/cache/hdf5_reader.hpp"

namespace {

namespace fs = std::filesystem;
using weft::app::test::kSmallDrape;
using weft::app::test::run_weft;
using weft::app::test::temp_dir;
using weft::app::test::write;

// Overwrites 4 bytes inside the positions of frame index `k` of the cache's first cloth, found by their bytes.
void damage_frame(const fs::path& cache, int k) {
  std::string needle;
  {
    const weft::cache::Hdf5Reader r(cache.string());
    const weft::Vec3s x = r.positions(0, k);
    needle.assign(reinterpret_cast<const char*>(x.data()), sizeof(weft::Vec3) * x.size());
  }
  std::fstream f(cache, std::ios::in | std::ios::out | std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const auto at = bytes.find(needle);
  ASSERT_NE(at, std::string::npos);
  f.seekp(static_cast<std::streamoff>(at + 16));
  f.write("\x5a\x5a\x5a\x5a", 4);
}

TEST(DamagedCache, ResumeRefusesADamagedKeptFrameAndExportWritesNothing) {
  const fs::path dir = temp_dir();
  const fs::path scene = write(dir / "s.json", kSmallDrape);
  const fs::path out = dir / "out";
  ASSERT_EQ(run_weft("run " + scene.string() + " -o " + out.string() + " --quiet").exit_code, 0);
  damage_frame(out / "cache.h5", 4);  // frame 5 of 8

  const auto resumed = run_weft("run " + scene.string() + " -o " + out.string() + " --resume");
  EXPECT_EQ(resumed.exit_code, 3) << resumed.output;
  EXPECT_NE(resumed.output.find("cache '" + (out / "cache.h5").string() + "' is damaged at frame 5"), std::string::npos)
      << resumed.output;

  const auto exported = run_weft("export " + (out / "cache.h5").string() + " --obj " + (dir / "e").string());
  EXPECT_EQ(exported.exit_code, 3) << exported.output;
  EXPECT_NE(exported.output.find("is damaged at frame 5"), std::string::npos) << exported.output;
  EXPECT_FALSE(fs::exists(dir / "e" / "obj")) << "no OBJ file may be written from a damaged cache";
  // The frames before the damage still export.
  const auto head =
      run_weft("export " + (out / "cache.h5").string() + " --obj " + (dir / "h").string() + " --frames 1:4");
  EXPECT_EQ(head.exit_code, 0) << head.output;
}

TEST(DamagedCache, DiffAndExportSayTheyLeaveOutAKilledRunsUnfinishedFrame) {
  const fs::path dir = temp_dir();
  const fs::path scene = write(dir / "s.json", kSmallDrape);
  const fs::path out = dir / "out";
  setenv("WEFT_TEST_KILL", "cache-write:5", 1);  // frame 5's rows flushed, not committed
  const auto killed = run_weft("run " + scene.string() + " -o " + out.string() + " --quiet");
  unsetenv("WEFT_TEST_KILL");
  ASSERT_EQ(killed.exit_code, 128 + 9) << killed.output;
  const std::string note = "holds an unfinished frame (a killed run's, not counted): it is left out";
  const auto exported = run_weft("export " + (out / "cache.h5").string() + " --obj " + (dir / "e").string());
  EXPECT_EQ(exported.exit_code, 0) << exported.output;
  EXPECT_NE(exported.output.find(note), std::string::npos) << exported.output;
  EXPECT_NE(exported.output.find("exported 4 frames"), std::string::npos) << exported.output;
  const auto diffed = run_weft("diff " + (out / "cache.h5").string() + " " + (out / "cache.h5").string());
  EXPECT_EQ(diffed.exit_code, 0) << diffed.output;
  EXPECT_NE(diffed.output.find(note), std::string::npos) << diffed.output;
}

}  // namespace
