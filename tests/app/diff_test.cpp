// `weft diff` and `weft export` end to end: exit codes 0/1/2/3 (README.md, "Exit codes"), messages naming the
// file, damaged caches, and OBJ files that hold the cache's positions.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_util.hpp"
#include "weft/cache/hdf5_reader.hpp"
#include "weft/cache/hdf5_writer.hpp"
#include "weft/cache/obj_writer.hpp"

namespace {

namespace fs = std::filesystem;
using weft::Tris;
using weft::Vec3;
using weft::Vec3s;
using weft::app::test::Result;
using weft::app::test::run_weft;
using weft::app::test::temp_dir;
using weft::app::test::write;
using weft::test_support::is_near;

constexpr int kSide = 24;    // vertices per side of the sheet
constexpr int kFrames = 16;  // frames 1..16

Tris grid_triangles() {
  Tris t;
  for (int i = 0; i + 1 < kSide; ++i)
    for (int j = 0; j + 1 < kSide; ++j) {
      const int v = i * kSide + j;
      t.push_back({v, v + 1, v + kSide + 1});
      t.push_back({v, v + kSide + 1, v + kSide});
    }
  return t;
}

// A 1 m sheet of kSide x kSide vertices with a travelling wave; `offset` is added to vertex `moved` at frame
// `moved_frame`.
std::string write_cache(const fs::path& path, const std::string& name = "sheet", int frames = kFrames,
                        int moved_frame = 0, int moved = 0, const Vec3& offset = Vec3::Zero()) {
  weft::cache::Hdf5Writer writer(path.string(), {{name, kSide * kSide, grid_triangles()}}, 24.0);
  for (int f = 1; f <= frames; ++f) {
    Vec3s x;
    for (int i = 0; i < kSide; ++i)
      for (int j = 0; j < kSide; ++j) {
        const double u = double(j) / (kSide - 1), v = double(i) / (kSide - 1);
        x.emplace_back(u, 0.1 * std::sin(6.0 * u + 0.3 * f) * v, v);
      }
    if (f == moved_frame) x[static_cast<std::size_t>(moved)] += offset;
    writer.write_frame(f, f / 24.0, {&x});
  }
  writer.close();
  return path.string();
}

std::string read_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_bytes(const fs::path& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

bool has(const Result& r, const std::string& text) { return r.output.find(text) != std::string::npos; }

TEST(DiffCli, IdenticalCachesExitZero) {
  const fs::path dir = temp_dir();
  const std::string a = write_cache(dir / "a.h5");
  const std::string b = write_cache(dir / "b.h5");
  for (const std::string& other : {a, b}) {
    const Result r = run_weft("diff " + a + " " + other);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_TRUE(has(r, "all 16 frames within tolerance")) << r.output;
    EXPECT_TRUE(has(r, "summary: 0 of 16 frames over tolerance")) << r.output;
    EXPECT_TRUE(has(r, "frame    max (m)")) << r.output;
  }
}

TEST(DiffCli, PerturbedCacheExitsOneUnlessWithinTolerance) {
  const fs::path dir = temp_dir();
  const std::string a = write_cache(dir / "a.h5");
  const std::string b = write_cache(dir / "b.h5", "sheet", kFrames, 7, 100, Vec3(0, 1e-3, 0));
  const Result strict = run_weft("diff " + a + " " + b);
  EXPECT_EQ(strict.exit_code, 1) << strict.output;
  EXPECT_TRUE(has(strict, "first frame over tolerance: 7 (max 1.000e-03 m > allowed 0.000e+00 m, at sheet:100)"))
      << strict.output;
  EXPECT_TRUE(has(strict, "summary: 1 of 16 frames over tolerance; largest max 1.000e-03 m")) << strict.output;
  // A factor 2 either side of the 1e-3 m deviation; the diagonal is about sqrt(2) m, so 1e-3 per metre of it allows
  // 1.4e-3 m.
  EXPECT_EQ(run_weft("diff " + a + " " + b + " --tol-abs 2e-3").exit_code, 0);
  EXPECT_EQ(run_weft("diff " + a + " " + b + " --tol-abs 5e-4").exit_code, 1);
  EXPECT_EQ(run_weft("diff " + a + " " + b + " --tol-rel 1e-3").exit_code, 0);
  EXPECT_EQ(run_weft("diff " + a + " " + b + " --tol-rel 3e-4").exit_code, 1);
  EXPECT_EQ(run_weft("diff " + a + " " + b + " --frames 8:16").exit_code, 0);  // frame 7 left out
}

TEST(DiffCli, NonFinitePositionsAreOverAnyTolerance) {
  const fs::path dir = temp_dir();
  const std::string a = write_cache(dir / "a.h5");
  const std::string b = write_cache(dir / "b.h5", "sheet", kFrames, 4, 10, Vec3(std::nan(""), 0, 0));
  const Result r = run_weft("diff " + a + " " + b + " --tol-abs 1e3");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(has(r, "first frame over tolerance: 4 (non-finite vertices: 1, the first at sheet:10)")) << r.output;
  EXPECT_TRUE(has(r, "over (1 non-finite)")) << r.output;
}

TEST(DiffCli, IncompatibleCachesExitTwo) {
  const fs::path dir = temp_dir();
  const std::string a = write_cache(dir / "a.h5");
  const std::string renamed = write_cache(dir / "renamed.h5", "cape");
  const Result r1 = run_weft("diff " + a + " " + renamed);
  EXPECT_EQ(r1.exit_code, 2) << r1.output;
  EXPECT_TRUE(has(r1, renamed + ": expected the cloths of " + a + " (sheet), got (cape)")) << r1.output;

  const std::string shorter = write_cache(dir / "shorter.h5", "sheet", 10);
  const Result r2 = run_weft("diff " + a + " " + shorter);
  EXPECT_EQ(r2.exit_code, 2) << r2.output;
  EXPECT_TRUE(has(r2, shorter + ": expected the frames of " + a + ", 1:16, got 1:10")) << r2.output;
  EXPECT_EQ(run_weft("diff " + a + " " + shorter + " --frames 1:10").exit_code, 0);
  const Result r3 = run_weft("diff " + a + " " + shorter + " --frames 5:12");
  EXPECT_EQ(r3.exit_code, 2) << r3.output;
  EXPECT_TRUE(has(r3, shorter + ": --frames 5:12: frame 11 is not in the cache (it has 1:10)")) << r3.output;
}

TEST(DiffCli, BadUsageExitsTwo) {
  const fs::path dir = temp_dir();
  const std::string a = write_cache(dir / "a.h5");
  for (const char* args :
       {"--tol-abs -1", "--tol-rel -1e-3", "--tol-abs nan", "--tol-rel inf", "--tol-abs x", "--frames 3",
        "--frames 1-3", "--frames a:b", "--frames 4:2", "--frames 1:", "--frames 1:2x", "--bogus"}) {
    const Result r = run_weft("diff " + a + " " + a + " " + std::string(args));
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.output;
  }
  EXPECT_TRUE(has(run_weft("diff " + a + " " + a + " --tol-abs -1"), "--tol-abs: expected a finite number >= 0"));
  EXPECT_TRUE(has(run_weft("diff " + a + " " + a + " --frames 1-3"), "--frames: expected A:B with whole numbers"));
  EXPECT_EQ(run_weft("diff " + a).exit_code, 2);  // one cache only
}

TEST(DiffCli, UnreadableCachesExitThreeNamingTheFile) {
  const fs::path dir = temp_dir();
  const std::string a = write_cache(dir / "a.h5");
  const std::string bytes = read_bytes(a);

  const fs::path text = write(dir / "text.h5", "not an HDF5 file\n");
  const fs::path truncated = dir / "truncated.h5";
  write_bytes(truncated, bytes.substr(0, bytes.size() / 2));
  // An HDF5 file of another format: the root attribute's value renamed in place (superblock 0 has no checksums).
  std::string other = bytes;
  const auto at = other.find("weft-cache");
  ASSERT_NE(at, std::string::npos);
  other.replace(at, 10, "some-thing");
  const fs::path foreign = dir / "foreign.h5";
  write_bytes(foreign, other);

  struct Case {
    fs::path path;
    std::string reason;
  };
  for (const Case& c :
       {Case{dir / "missing.h5", "no such file"}, Case{dir, "it is a directory"}, Case{text, "not an HDF5 file"},
        Case{truncated, "cannot open cache"}, Case{foreign, "not a weft cache"}}) {
    for (const std::string& args : {a + " " + c.path.string(), c.path.string() + " " + a}) {
      const Result r = run_weft("diff " + args);
      EXPECT_EQ(r.exit_code, 3) << args << ": " << r.output;
      EXPECT_TRUE(has(r, "'" + c.path.string() + "'")) << r.output;
      EXPECT_TRUE(has(r, c.reason)) << c.reason << " in " << r.output;
    }
  }
}

TEST(DiffCli, OverwrittenBytesGiveAnIoErrorOrACleanVerdictNeverACrash) {
  const fs::path dir = temp_dir();
  const std::string a = write_cache(dir / "a.h5");
  const std::string bytes = read_bytes(a);
  // 256 bytes of 0xA5 every 1 KiB through the first 8 KiB, where HDF5 keeps the superblock, object headers, heaps
  // and the triangles (exit 3 expected), and at each eighth of the file, mostly positions (a verdict expected).
  std::vector<std::size_t> offsets;
  for (std::size_t at = 0; at < 8192; at += 1024) offsets.push_back(at);
  for (int k = 1; k < 8; ++k) offsets.push_back(bytes.size() * k / 8);
  int io_errors = 0, verdicts = 0;
  for (const std::size_t at : offsets) {
    std::string damaged = bytes;
    damaged.replace(at, 256, std::string(256, '\xA5'));
    const fs::path path = dir / ("damaged_" + std::to_string(at) + ".h5");
    write_bytes(path, damaged);
    const Result r = run_weft("diff " + a + " " + path.string());
    if (r.exit_code == 3) {
      ++io_errors;
      EXPECT_TRUE(has(r, "'" + path.string() + "'")) << r.output;
    } else {
      ++verdicts;
      EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << "at byte " << at << ": exit " << r.exit_code << "\n"
                                                        << r.output;
      EXPECT_TRUE(has(r, "summary:")) << r.output;
    }
  }
  EXPECT_GT(io_errors, 0);
  EXPECT_GT(verdicts, 0);
}

// The vertex lines of an OBJ file.
Vec3s obj_vertices(const fs::path& path) {
  Vec3s x;
  std::ifstream in(path);
  std::string tag;
  double a, b, c;
  for (std::string line; std::getline(in, line);) {
    std::istringstream s(line);
    if (s >> tag && tag == "v" && s >> a >> b >> c) x.emplace_back(a, b, c);
  }
  return x;
}

TEST(ExportCli, WritesTheObjSequenceWithTheCachesPositions) {
  const fs::path dir = temp_dir();
  const std::string a = write_cache(dir / "a.h5");
  const Result r = run_weft("export " + a + " --obj " + (dir / "out").string() + " --frames 3:5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(has(r, "exported 3 frames")) << r.output;
  const weft::cache::Hdf5Reader reader(a);
  for (int f = 1; f <= kFrames; ++f) {
    const fs::path path = weft::cache::obj_frame_path((dir / "out").string(), "sheet", f);
    ASSERT_EQ(fs::exists(path), f >= 3 && f <= 5) << path;
    if (!fs::exists(path)) continue;
    const Vec3s x = obj_vertices(path);
    const Vec3s expected = reader.positions(0, f - 1);
    ASSERT_EQ(x.size(), expected.size());
    // %.9g keeps 9 significant digits: half a unit in the 9th is 5e-9 relative per coordinate, so sqrt(3) x 5e-9
    // of the norm; abs 0, since 0 prints exactly.
    for (std::size_t v = 0; v < x.size(); ++v) EXPECT_TRUE(is_near(x[v], expected[v], 0.0, 1e-8)) << "vertex " << v;
  }
  EXPECT_FALSE(fs::exists(dir / "out" / "obj" / "sheet.0002.obj.tmp"));
}

TEST(ExportCli, MissingFramesExitTwoAndUnreadableCachesThree) {
  const fs::path dir = temp_dir();
  const std::string a = write_cache(dir / "a.h5");
  const Result missing = run_weft("export " + a + " --obj " + (dir / "out").string() + " --frames 10:20");
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_TRUE(has(missing, a + ": --frames 10:20: frame 17 is not in the cache (it has 1:16)")) << missing.output;
  EXPECT_FALSE(fs::exists(dir / "out" / "obj" / "sheet.0010.obj"));  // checked before writing anything

  EXPECT_EQ(run_weft("export " + a + " --obj " + (dir / "out").string() + " --frames x").exit_code, 2);
  EXPECT_EQ(run_weft("export " + a).exit_code, 2);  // --obj is required

  const Result unreadable = run_weft("export " + (dir / "none.h5").string() + " --obj " + (dir / "out").string());
  EXPECT_EQ(unreadable.exit_code, 3) << unreadable.output;
  EXPECT_TRUE(has(unreadable, (dir / "none.h5").string())) << unreadable.output;

  write(dir / "file", "not a directory");
  const Result unwritable = run_weft("export " + a + " --obj " + (dir / "file").string());
  EXPECT_EQ(unwritable.exit_code, 3) << unwritable.output;
}

TEST(ExportCli, ReproducesTheObjFilesOfARun) {
  // A 6 x 6 sheet over a ball for 3 frames, written as both caches: export must give the run's OBJ files, byte for
  // byte (same names, same %.9g numbers).
  const fs::path dir = temp_dir();
  const fs::path scene = write(dir / "s.json", R"({
  "frames": {"start": 1, "end": 3, "fps": 24},
  "cloths": [{"name": "sheet", "mesh": {"grid": {"size": [0.5, 0.5], "resolution": [6, 6]}},
              "transform": {"translate": [0, 0.3, 0]}, "material": {"preset": "cotton"}}],
  "obstacles": [{"name": "ball", "shape": {"sphere": {"radius": 0.2}}}],
  "output": {"dir": "unused", "hdf5": true, "obj": true}
})");
  ASSERT_EQ(run_weft("run " + scene.string() + " -o " + (dir / "run").string() + " --quiet").exit_code, 0);
  const Result r = run_weft("export " + (dir / "run" / "cache.h5").string() + " --obj " + (dir / "export").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir / "run" / "obj")) {
    const fs::path exported = dir / "export" / "obj" / entry.path().filename();
    ASSERT_TRUE(fs::exists(exported)) << exported;
    EXPECT_EQ(read_bytes(entry.path()), read_bytes(exported)) << exported;
    ++files;
  }
  EXPECT_EQ(files, 3);
  int exported_files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir / "export" / "obj")) ++exported_files;
  EXPECT_EQ(exported_files, 3);
}

}  // namespace
