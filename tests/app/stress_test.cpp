// The stress suite of issue 7 (scenes/stress/, scripts/stress.sh) in CI: every stress scene, reduced (grids at half
// resolution, at least 8 vertices a side), runs under a time limit and meets the suite's acceptance, checked from
// run.json and the cache: exit 0 or 4 with its reason, or 1 with a diagnostic; never a hang, a signal, a NaN or
// infinite position, an explosion, or a vertex through a thin obstacle. The criteria are those of
// scenes/stress/README.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_util.hpp"
#include "weft/cache/hdf5_reader.hpp"

namespace {

namespace fs = std::filesystem;
using weft::Vec3;
using weft::Vec3s;
using weft::app::test::run_weft_within;
using weft::app::test::temp_dir;
using weft::app::test::write;

const fs::path kStressDir = fs::path(WEFT_SOURCE_DIR) / "scenes" / "stress";

// Explosion: a vertex faster than this between two frames (m/s; the suite's fastest forcing is a 20 m/s sphere)...
constexpr double kMaxSpeed = 50.0;
// ... or farther than this from the cloths' bounding box at the first frame (m; each case keeps within about 1 m).
constexpr double kMaxEscape = 3.0;
// A thin-obstacle crossing: a vertex that starts over a static box this far inside its footprint (m) and ends below it.
constexpr double kFootprintMargin = 0.1;
// Time limit per reduced case, s: each takes at most about 3 s on 2 cores, so running out of it is a hang.
constexpr int kTimeLimit = 120;

std::vector<std::string> stress_cases() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(kStressDir))
    if (entry.path().extension() == ".json") names.push_back(entry.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

// Grid vertex index `v` of an nx x nz grid, moved to the nearest vertex of an rx x rz grid over the same rectangle.
int remap_vertex(int v, int nx, int nz, int rx, int rz) {
  const int i = v % nx, j = v / nx;
  const int ri = int(std::lround(double(i) * (rx - 1) / (nx - 1)));
  const int rj = int(std::lround(double(j) * (rz - 1) / (nz - 1)));
  return ri + rx * rj;
}

// The scene at half the grid resolution (at least 8 vertices a side), pins by index moved along; frames as shipped.
nlohmann::json reduced(nlohmann::json s) {
  for (auto& cloth : s["cloths"]) {
    auto& grid = cloth["mesh"]["grid"];
    if (grid.is_null()) continue;
    const int nx = grid["resolution"][0], nz = grid["resolution"][1];
    const int rx = std::max(8, (nx + 1) / 2), rz = std::max(8, (nz + 1) / 2);
    grid["resolution"] = {rx, rz};
    if (!cloth.contains("pins")) continue;
    for (auto& pin : cloth["pins"]) {
      if (!pin.contains("vertices")) continue;
      std::vector<int> moved;
      for (int v : pin["vertices"]) moved.push_back(remap_vertex(v, nx, nz, rx, rz));
      pin["vertices"] = moved;
    }
  }
  s.erase("output");
  return s;
}

// A static, unrotated box obstacle of the scene: world extents, m.
struct StaticBox {
  Vec3 lo, hi;
};

std::vector<StaticBox> static_boxes(const nlohmann::json& s) {
  std::vector<StaticBox> boxes;
  if (!s.contains("obstacles")) return boxes;
  for (const auto& o : s["obstacles"]) {
    if (!o["shape"].contains("box") || o.contains("motion")) continue;
    const auto& t = o.value("transform", nlohmann::json::object());
    if (t.contains("rotate")) continue;
    const double scale = t.value("scale", 1.0);
    Vec3 centre = Vec3::Zero(), size;
    if (t.contains("translate")) centre = Vec3(t["translate"][0], t["translate"][1], t["translate"][2]);
    size = scale * Vec3(o["shape"]["box"]["size"][0], o["shape"]["box"]["size"][1], o["shape"]["box"]["size"][2]);
    boxes.push_back({centre - 0.5 * size, centre + 0.5 * size});
  }
  return boxes;
}

// What the cache shows: non-finite positions, the fastest frame-to-frame motion, the farthest escape and the vertices
// that went through a static box.
struct CacheFindings {
  int frames = 0;
  int non_finite = 0;
  double max_speed = 0.0;   ///< m/s
  double max_escape = 0.0;  ///< m
  int through = 0;
};

CacheFindings inspect_cache(const fs::path& path, double fps, const std::vector<StaticBox>& boxes) {
  CacheFindings c;
  const weft::cache::Hdf5Reader reader(path.string());
  c.frames = reader.frame_count();
  const std::vector<int> numbers = reader.frames();
  const int cloths = int(reader.cloth_names().size());
  std::vector<Vec3s> first, previous;
  for (int k = 0; k < c.frames; ++k) {
    std::vector<Vec3s> now;
    for (int i = 0; i < cloths; ++i) now.push_back(reader.positions(i, k));
    for (const Vec3s& xs : now)
      for (const Vec3& x : xs) c.non_finite += !x.allFinite();
    if (c.non_finite > 0) return c;  // distances of NaN mean nothing
    if (k == 0) first = now;
    weft::Box3 start;
    for (const Vec3s& xs : first)
      for (const Vec3& x : xs) start.extend(x);
    for (int i = 0; i < cloths; ++i) {
      for (size_t v = 0; v < now[i].size(); ++v) {
        const Vec3& x = now[i][v];
        c.max_escape = std::max(c.max_escape, (x - x.cwiseMax(start.min()).cwiseMin(start.max())).norm());
        if (k > 0)
          c.max_speed = std::max(c.max_speed, (x - previous[i][v]).norm() * fps / (numbers[k] - numbers[k - 1]));
      }
    }
    previous = std::move(now);
  }
  // Through a thin obstacle: started over the box's top well inside its footprint, ended under its bottom face.
  for (const StaticBox& b : boxes) {
    for (int i = 0; i < cloths && c.frames > 0; ++i) {
      for (size_t v = 0; v < first[i].size(); ++v) {
        const Vec3 &x0 = first[i][v], &x1 = previous[i][v];
        const bool is_over = x0.y() >= b.hi.y() && x0.x() > b.lo.x() + kFootprintMargin &&
                             x0.x() < b.hi.x() - kFootprintMargin && x0.z() > b.lo.z() + kFootprintMargin &&
                             x0.z() < b.hi.z() - kFootprintMargin;
        const bool is_under =
            x1.y() < b.lo.y() && x1.x() > b.lo.x() && x1.x() < b.hi.x() && x1.z() > b.lo.z() && x1.z() < b.hi.z();
        c.through += is_over && is_under;
      }
    }
  }
  return c;
}

// Cases whose outcome the physics decides, beyond the one-sided acceptance: it must not drift.
int expected_exit(const std::string& name) {
  if (name == "stretched") return 4;  // pins pull the sheet to 1.5x, the strain limit allows 1.1x
  if (name == "crushed") return 4;    // a 0.1 mm gap cannot keep cotton (0.318 mm) a thickness from both boxes
  return -1;                          // any that the acceptance allows
}

class StressScene : public ::testing::TestWithParam<std::string> {};

TEST_P(StressScene, ReducedRunMeetsTheAcceptance) {
  const std::string name = GetParam();
  const nlohmann::json shipped = nlohmann::json::parse(std::ifstream(kStressDir / (name + ".json")));
  const nlohmann::json scene = reduced(shipped);
  const fs::path dir = temp_dir();
  const fs::path path = write(dir / (name + ".json"), scene.dump(2));
  const auto r = run_weft_within(kTimeLimit, "run " + path.string() + " -o " + (dir / "out").string() + " --quiet");

  // Finished or failed cleanly: no hang (timeout's 124/137), no signal (128 + N, or -1), no other exit code.
  ASSERT_NE(r.exit_code, 124) << "no exit within " << kTimeLimit << " s\n" << r.output;
  ASSERT_NE(r.exit_code, 137) << "no exit within " << kTimeLimit << " s\n" << r.output;
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1 || r.exit_code == 4) << "exit " << r.exit_code << "\n" << r.output;
  EXPECT_EQ(r.output.find("internal error"), std::string::npos) << r.output;
  if (r.exit_code == 1) {
    EXPECT_NE(r.output.find("weft: error: simulation failed at frame"), std::string::npos) << r.output;
  }
  if (r.exit_code == 4) {
    EXPECT_NE(r.output.find("weft: quality check failed: frame"), std::string::npos) << r.output;
  }
  if (expected_exit(name) >= 0) {
    EXPECT_EQ(r.exit_code, expected_exit(name)) << r.output;
  }

  const nlohmann::json log = nlohmann::json::parse(std::ifstream(dir / "out" / "run.json"));
  const int start = shipped["frames"].value("start", 1), end = shipped["frames"]["end"];
  if (r.exit_code != 1) {
    EXPECT_EQ(log["frames"].size(), size_t(end - start + 1));
  }
  EXPECT_EQ(log["totals"]["exit_code"].get<int>(), r.exit_code);
  for (const auto& f : log["frames"]) EXPECT_FALSE(f["max_strain"].is_null()) << "frame " << f["frame"];  // a NaN

  const double fps = shipped["frames"].value("fps", 24.0);
  const CacheFindings c = inspect_cache(dir / "out" / "cache.h5", fps, static_boxes(scene));
  EXPECT_EQ(size_t(c.frames), log["frames"].size());
  EXPECT_EQ(c.non_finite, 0);
  EXPECT_LE(c.max_speed, kMaxSpeed) << "explosion";
  EXPECT_LE(c.max_escape, kMaxEscape) << "explosion";
  EXPECT_EQ(c.through, 0) << "vertices through a static box";
  // A yanked sticky zone lets go.
  if (scene.contains("sticky_zones") && !log["frames"].empty()) {
    EXPECT_GT(log["frames"].back()["broken_attachments"].get<int>(), 0);
  }
}

INSTANTIATE_TEST_SUITE_P(Suite, StressScene, ::testing::ValuesIn(stress_cases()),
                         [](const ::testing::TestParamInfo<std::string>& info) { return info.param; });

}  // namespace
