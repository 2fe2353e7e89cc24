// Scenes and inputs that used to hang a farm slot or exhaust its memory are refused at once, with the file and the
// field named and a documented exit code. Every run is bounded by a timeout, so a regression fails instead of hanging.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <array>
#include <sstream>
#include <string>
#include <vector>

#include "cli_util.hpp"

namespace {

namespace fs = std::filesystem;
using weft::app::test::Result;
using weft::app::test::run_shell;
using weft::app::test::run_weft_within;
using weft::app::test::temp_dir;
using weft::app::test::write;

// Every command of these tests ends well within this (each takes well under a second when it refuses).
constexpr int kTimeLimit = 20;

// A 4 x 4 sheet with `frames` as the value of "frames" and `mesh` as its mesh.
std::string scene_text(const std::string& frames,
                       const std::string& mesh = R"({"grid": {"size": [1, 1], "resolution": [4, 4]}})") {
  return R"({"frames": )" + frames + R"(, "cloths": [{"name": "sheet", "mesh": )" + mesh +
         R"(, "material": {"preset": "cotton"}}]})";
}

bool contains(const Result& r, const std::string& text) { return r.output.find(text) != std::string::npos; }

TEST(Limits, FramesUpToIntMaxAreRefusedInsteadOfRunningForEver) {
  const fs::path dir = temp_dir();
  const fs::path scene = write(dir / "s.json", scene_text(R"({"start": 2147483640, "end": 2147483647})"));
  const Result r = run_weft_within(kTimeLimit, "run " + scene.string() + " -o " + (dir / "out").string() + " --quiet");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r, "s.json:1:22: /frames/start: expected an integer in [-10000000, 9999999], got 2147483640"))
      << r.output;
}

TEST(Limits, CheckRefusesAStartOfIntMin) {
  const fs::path dir = temp_dir();
  const fs::path scene = write(dir / "s.json", scene_text(R"({"start": -2147483648, "end": 10})"));
  const Result r = run_weft_within(kTimeLimit, "check " + scene.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r, "/frames/start: expected an integer in [-10000000, 9999999], got -2147483648")) << r.output;
  EXPECT_FALSE(contains(r, "to simulate")) << r.output;
}

TEST(Limits, TheLastAllowedFrameNumbersRunToTheEnd) {
  const fs::path dir = temp_dir();
  const fs::path scene = write(dir / "s.json", scene_text(R"({"start": 9999997, "end": 10000000})"));
  const Result r = run_weft_within(kTimeLimit, "run " + scene.string() + " -o " + (dir / "out").string() + " --quiet");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const Result c = run_weft_within(kTimeLimit, "check " + scene.string());
  EXPECT_TRUE(contains(c, "frames: 9999997..10000000 at 24 fps (3 to simulate)")) << c.output;
}

TEST(Limits, TinyFpsIsRefusedByCheckAndRun) {
  const fs::path dir = temp_dir();
  const fs::path scene = write(dir / "s.json", scene_text(R"({"end": 3, "fps": 1e-300})"));
  for (const std::string& command :
       {"check " + scene.string(), "run " + scene.string() + " -o " + (dir / "out").string() + " --quiet"}) {
    const Result r = run_weft_within(kTimeLimit, command);
    EXPECT_EQ(r.exit_code, 2) << command << "\n" << r.output;
    EXPECT_TRUE(contains(r, "s.json:1:30: /frames/fps: expected a number in [0.001, 1e+05], got 1e-300")) << r.output;
  }
}

TEST(Limits, AbsurdSubstepsPerFrameAreRefusedByCheckAndRun) {
  const fs::path dir = temp_dir();
  const fs::path scene =
      write(dir / "s.json", R"({"frames": {"end": 3, "fps": 0.001}, "solver": {"dt_max": 1e-7, "dt_min": 1e-8},
  "cloths": [{"name": "sheet", "mesh": {"grid": {"size": [1, 1], "resolution": [4, 4]}}, "material": {"preset": "cotton"}}]})");
  for (const std::string& command :
       {"check " + scene.string(), "run " + scene.string() + " -o " + (dir / "out").string() + " --quiet"}) {
    const Result r = run_weft_within(kTimeLimit, command);
    EXPECT_EQ(r.exit_code, 2) << command << "\n" << r.output;
    EXPECT_TRUE(
        contains(r, "/solver/dt_max: a frame of 1e+03 s at solver.dt_max 1e-07 s takes at least 1e+10 substeps"))
        << r.output;
  }
}

TEST(Limits, AbsurdSubstepsAtTheStableStepAreRefusedByCheckAndRun) {
  // A very stiff bend on 2.5 cm edges, undamped (Kelvin-Voigt damping would make it stable to 2 tau), needs about
  // 4e-9 s steps (B = 1e8 N m): 1e7 a frame. With dt_min lowered the stepper would take them all (before: check exit 0,
  // run never ended).
  const fs::path dir = temp_dir();
  const fs::path scene = write(dir / "s.json", R"({"frames": {"end": 2}, "solver": {"dt_min": 1e-12},
  "cloths": [{"name": "sheet", "mesh": {"grid": {"size": [1, 1], "resolution": [40, 40]}},
              "material": {"preset": "cotton", "bending_stiffness": 1e8, "damping": 0}}]})");
  for (const std::string& command :
       {"check " + scene.string(), "run " + scene.string() + " -o " + (dir / "out").string() + " --quiet"}) {
    const Result r = run_weft_within(kTimeLimit, command);
    EXPECT_EQ(r.exit_code, 2) << command << "\n" << r.output;
    EXPECT_TRUE(contains(r,
                         "s.json:1:12: /frames/fps: a frame of 0.0417 s at the stable dt 3.55e-09 s (the stiffest "
                         "material on the shortest edge) takes about 1.17e+07 substeps; at most 1000000 per frame "
                         "are allowed"))
        << r.output;
  }
}

TEST(Limits, AFifoSceneOrMeshIsRefusedInsteadOfBlocking) {
  const fs::path dir = temp_dir();
  const fs::path fifo = dir / "pipe.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  Result r = run_weft_within(kTimeLimit, "check " + fifo.string());
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_TRUE(contains(r, fifo.string() + ": cannot read scene: is a FIFO (named pipe); only regular files are read"))
      << r.output;

  ASSERT_EQ(::mkfifo((dir / "cloth.obj").c_str(), 0600), 0);
  const fs::path scene = write(dir / "s.json", scene_text(R"({"end": 3})", R"({"file": "cloth.obj"})"));
  r = run_weft_within(kTimeLimit, "run " + scene.string() + " -o " + (dir / "out").string() + " --quiet");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_TRUE(contains(r, "/cloths/0/mesh/file: cannot read mesh 'cloth.obj'")) << r.output;
  EXPECT_TRUE(contains(r, "is a FIFO (named pipe); only regular files are read")) << r.output;
}

TEST(Limits, DevZeroAsTheSceneIsRefusedWithinAGigabyte) {
  // ulimit -v: before, reading /dev/zero grew until the 1 GiB ran out (and without it, until the node's memory did).
  const Result r = run_shell("ulimit -v 1048576; timeout --kill-after=10 " + std::to_string(kTimeLimit) + " " +
                             WEFT_BINARY + " check /dev/zero");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_TRUE(contains(r, "/dev/zero: cannot read scene: is a character device; only regular files are read"))
      << r.output;
}

// `args` of weft with at most 1 GiB of address space and WEFT_MAX_MEMORY=`limit`, under the time limit.
Result run_weft_in_a_gigabyte(const std::string& args, const std::string& limit = "8G") {
  return run_shell("ulimit -v 1048576; WEFT_MAX_MEMORY=" + limit + " timeout --kill-after=10 " +
                   std::to_string(kTimeLimit) + " " + WEFT_BINARY + " " + args);
}

TEST(Limits, AGridTooBigForMemoryIsRefusedByCheckAndRunWithinAGigabyte) {
  // 2^24 vertices (the grid limit) with self-collision: about 204 GiB. Before, check died of bad_alloc (exit 1)
  // without naming a field, after 5.4 GB.
  const fs::path dir = temp_dir();
  const fs::path scene = write(dir / "s.json", R"({"frames": {"end": 3}, "solver": {"self_collision": true},
  "cloths": [{"name": "sheet", "mesh": {"grid": {"size": [1, 1], "resolution": [4096, 4096]}},
              "material": {"preset": "cotton"}}]})");
  for (const std::string& command :
       {"check " + scene.string(), "run " + scene.string() + " -o " + (dir / "out").string() + " --quiet"}) {
    const Result r = run_weft_in_a_gigabyte(command);
    EXPECT_EQ(r.exit_code, 2) << command << "\n" << r.output;
    EXPECT_TRUE(contains(r,
                         "s.json:2:80: /cloths/0/mesh/grid/resolution: this scene needs about 204 GiB of memory "
                         "(this cloth, 16777216 vertices and 33538050 triangles with self-collision: about 204 "
                         "GiB), more than the 8 GiB of WEFT_MAX_MEMORY"))
        << r.output;
  }
  EXPECT_FALSE(fs::exists(dir / "out" / "cache.h5"));
}

TEST(Limits, CheckShowsTheMemoryEstimateAndTheLimit) {
  const fs::path dir = temp_dir();
  const fs::path scene = write(dir / "s.json", scene_text(R"({"end": 3})"));
  const Result r = run_weft_in_a_gigabyte("check " + scene.string(), "2G");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(contains(r, "memory: about 47.8 MiB (limit 2 GiB, WEFT_MAX_MEMORY)")) << r.output;
}

TEST(Limits, AHugeUnknownKeyIsRefusedQuicklyAndNotEchoed) {
  // A 20 MiB key took 1.9 GB and 29 s in the did-you-mean, and the message echoed all of it.
  const fs::path dir = temp_dir();
  const fs::path scene =
      write(dir / "s.json", R"({"frames": {"end": 3}, ")" + std::string(20 << 20, 'k') + R"(": 1, "cloths": []})");
  const Result r = run_weft_in_a_gigabyte("check " + scene.string());
  EXPECT_EQ(r.exit_code, 2) << r.output.substr(0, 2000);
  EXPECT_TRUE(contains(r, "s.json:1:24: /" + std::string(57, 'k') + "... (20971520 characters): unknown key"))
      << r.output.substr(0, 2000);
  EXPECT_LT(r.output.size(), 1000u);
}

TEST(Limits, ObjOutputKeepsTheInputFilesVertexOrder) {
  const fs::path dir = temp_dir();
  // Faces that use the vertices last to first: assimp alone numbered them 3, 2, 0, 1.
  write(dir / "sheet.obj", "v 0 0 0\nv 0.5 0 0\nv 0.5 0 0.5\nv 0 0 0.5\nf 4 3 1\nf 3 2 1\n");
  const fs::path scene = write(dir / "s.json", R"({"frames": {"end": 2}, "output": {"obj": true},
  "cloths": [{"name": "sheet", "mesh": {"file": "sheet.obj"}, "material": {"preset": "cotton"}}]})");
  const Result r = run_weft_within(kTimeLimit, "run " + scene.string() + " -o " + (dir / "out").string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Frame 1 is the initial state: the input's positions, in the input's order.
  std::istringstream obj(weft::app::test::read(dir / "out" / "obj" / "sheet.0001.obj"));
  std::vector<std::array<double, 3>> v;
  std::string line;
  while (std::getline(obj, line)) {
    std::istringstream words(line);
    std::string tag;
    std::array<double, 3> x{};
    if (words >> tag && tag == "v" && words >> x[0] >> x[1] >> x[2]) v.push_back(x);
  }
  const std::vector<std::array<double, 3>> expected{{0, 0, 0}, {0.5, 0, 0}, {0.5, 0, 0.5}, {0, 0, 0.5}};
  EXPECT_EQ(v, expected);
}

TEST(Limits, ALongClothNameIsRefusedBeforeAnyOutput) {
  // Before: accepted, then the first OBJ write failed (exit 3) with the cache and run.json already begun.
  const fs::path dir = temp_dir();
  const fs::path scene = write(dir / "s.json", R"({"frames": {"end": 2}, "output": {"obj": true},
  "cloths": [{"name": ")" + std::string(300, 'n') + R"(", "mesh": {"grid": {"size": [1, 1], "resolution": [4, 4]}},
              "material": {"preset": "cotton"}}]})");
  const Result r = run_weft_within(kTimeLimit, "run " + scene.string() + " -o " + (dir / "out").string() + " --quiet");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r, "s.json:2:23: /cloths/0/name: expected a name of at most 240 characters")) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(Limits, AHugeSizeIsALocatedRangeError) {
  const fs::path dir = temp_dir();
  const fs::path scene =
      write(dir / "s.json", scene_text(R"({"end": 3})", R"({"grid": {"size": [1e308, 1e308], "resolution": [4, 4]}})"));
  const Result r = run_weft_within(kTimeLimit, "check " + scene.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r, "s.json:1:79: /cloths/0/mesh/grid/size: expected a cloth within 1e+06 m of the origin"))
      << r.output;
}

}  // namespace
