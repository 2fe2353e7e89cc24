// Issue 25: a run SIGKILLed at any of its write calls (strace's fault injection: every write, pwrite64, rename and
// ftruncate system call of a 6-frame self-colliding run, one kill per run), then resumed, ends with the outputs of
// an uninterrupted run bit for bit: cache positions, frame list, OBJ files and run.json's frames. Needs strace
// (scripts/setup.sh installs it). The kill points are split into shards so that ctest runs them side by side.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "cli_util.hpp"
#include "weft/cache/hdf5_reader.hpp"

namespace {

namespace fs = std::filesystem;
using weft::app::test::read;
using weft::app::test::run_shell;
using weft::app::test::run_weft;
using weft::app::test::write;

// A 8 x 8 sheet on a ball with self-collision, a sticky corner and OBJ output: every kind of state the checkpoint
// and the outputs hold. 6 frames.
const std::string kScene = R"({"frames": {"end": 6, "fps": 24},
  "solver": {"self_collision": true},
  "output": {"obj": true},
  "cloths": [{"name": "sheet", "mesh": {"grid": {"size": [1, 1], "resolution": [8, 8]}},
              "transform": {"translate": [0, 0.3, 0]}, "material": {"preset": "cotton"}}],
  "obstacles": [{"name": "ball", "shape": {"sphere": {"radius": 0.25}}}],
  "sticky_zones": [{"name": "corner", "cloth": "sheet", "frames": [3, 6],
                    "vertices": {"indices": [0, 1, 8]}, "target": {"world": true}, "stiffness": 5}]})";

// The system calls that change files: a kill just before any one of them is a kill point.
const std::vector<std::string> kSyscalls = {"write", "pwrite64", "rename", "ftruncate"};
constexpr int kShards = 4;

struct KillPoint {
  std::string syscall;
  int call = 0;  // 1-based, counted per system call as strace's inject=...:when= counts
};

std::string run_args(const fs::path& scene, const fs::path& out) {
  return "run " + scene.string() + " -o " + out.string() + " --quiet --threads 1";
}

// Every kill point of an uninterrupted run, from an strace log of it.
std::vector<KillPoint> kill_points(const fs::path& dir, const fs::path& scene) {
  const fs::path log = dir / "trace.txt";
  std::string calls;
  for (const std::string& s : kSyscalls) calls += (calls.empty() ? "" : ",") + s;
  const auto r = run_shell("strace -f -qq -o " + log.string() + " -e trace=" + calls + " " + WEFT_BINARY + " " +
                           run_args(scene, dir / "counted"));
  EXPECT_EQ(r.exit_code, 0) << "strace must be installed (scripts/setup.sh): " << r.output;
  std::vector<KillPoint> points;
  std::ifstream trace(log);
  std::map<std::string, int> counts;
  const std::regex call(R"(^(\d+ +)?(\w+)\()");
  for (std::string line; std::getline(trace, line);) {
    std::smatch m;
    if (!std::regex_search(line, m, call)) continue;
    const std::string name = m[2];
    if (std::find(kSyscalls.begin(), kSyscalls.end(), name) != kSyscalls.end())
      points.push_back({name, ++counts[name]});
  }
  return points;
}

std::string obj_files_of(const fs::path& dir) {
  std::string all;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir / "obj")) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) all += f.filename().string() + "\n" + read(f);
  return all;
}

// The frame numbers run.json lists, in order.
std::vector<int> logged_frames(const fs::path& dir) {
  std::vector<int> frames;
  const nlohmann::json log = nlohmann::json::parse(std::ifstream(dir / "run.json"));
  for (const auto& f : log.at("frames")) frames.push_back(f.at("frame").get<int>());
  return frames;
}

class KillAtEveryWrite : public ::testing::TestWithParam<int> {};

TEST_P(KillAtEveryWrite, ResumedRunEqualsTheUninterruptedOne) {
  const fs::path dir = weft::app::test::temp_dir();
  const fs::path scene = write(dir / "s.json", kScene);
  ASSERT_EQ(run_weft(run_args(scene, dir / "full")).exit_code, 0);
  const weft::cache::Hdf5Reader full((dir / "full" / "cache.h5").string());
  const std::string full_obj = obj_files_of(dir / "full");
  const std::vector<KillPoint> points = kill_points(dir, scene);
  // 6 frames: each writes the cache (two flushes), 6 OBJ files' worth of writes, run.json and a checkpoint.
  ASSERT_GT(points.size(), 150u);

  int tried = 0, rebuilt = 0;
  for (std::size_t p = GetParam(); p < points.size(); p += kShards) {
    const KillPoint& k = points[p];
    const std::string at = k.syscall + " call " + std::to_string(k.call);
    const fs::path out = dir / ("k" + std::to_string(p));
    const auto killed =
        run_shell("strace -f -qq -o /dev/null -e trace=" + k.syscall + " -e inject=" + k.syscall +
                  ":signal=SIGKILL:when=" + std::to_string(k.call) + " " + WEFT_BINARY + " " + run_args(scene, out));
    ASSERT_NE(killed.exit_code, 0) << at << ": the run was not killed";
    const auto resumed = run_weft("run " + scene.string() + " -o " + out.string() + " --resume --threads 1");
    ASSERT_EQ(resumed.exit_code, 0) << at << ": " << resumed.output;
    rebuilt += resumed.output.find("left open by a killed run") != std::string::npos;
    ++tried;

    const weft::cache::Hdf5Reader cache((out / "cache.h5").string());
    ASSERT_EQ(cache.frames(), full.frames()) << at;
    ASSERT_EQ(cache.incomplete_rows(), 0) << at;
    for (int f = 0; f < full.frame_count(); ++f) {
      const weft::Vec3s a = full.positions(0, f), b = cache.positions(0, f);
      for (std::size_t i = 0; i < a.size(); ++i) ASSERT_TRUE(a[i] == b[i]) << at << ", frame index " << f;
    }
    ASSERT_EQ(obj_files_of(out), full_obj) << at;
    ASSERT_EQ(logged_frames(out), (std::vector<int>{1, 2, 3, 4, 5, 6})) << at;
    fs::remove_all(out);
  }
  // Kills inside a frame's cache write leave the cache open: those resumes copied its complete frames.
  EXPECT_GT(rebuilt, 0);
  std::printf("kill points tried in this shard: %d of %zu (%d resumes copied a cache left open)\n", tried,
              points.size(), rebuilt);
}

INSTANTIATE_TEST_SUITE_P(Shard, KillAtEveryWrite, ::testing::Range(0, kShards));

}  // namespace
