// The shipped character end to end: a reduced character_drape (coarse cloth, few frames) runs clean, reports its
// distance-field work, and gives the same cache at any thread count; a bad animation name is a located error.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_util.hpp"
#include "weft/cache/hdf5_reader.hpp"

namespace {

namespace fs = std::filesystem;
using weft::app::test::run_weft;
using weft::app::test::temp_dir;
using weft::app::test::write;

const std::string kCharacter = std::string(WEFT_SOURCE_DIR) + "/assets/characters/BCN_Epileptic.X";

// A 0.6 m sheet (16 x 16) dropped 5 cm onto the figure's head, 10 frames of its animation at half speed.
std::string scene(const std::string& animation = R"({"name": "Epileptisch", "speed": 0.5})") {
  return R"({"frames": {"start": 1, "end": 10, "fps": 24},
    "cloths": [{"name": "kerchief", "mesh": {"grid": {"size": [0.6, 0.6], "resolution": [16, 16]}},
                "transform": {"translate": [0, 1.87, -0.05]}, "material": {"preset": "cotton"}}],
    "obstacles": [{"name": "body", "transform": {"translate": [0, 1.03, 0]}, "friction": 0.5,
                   "shape": {"mesh": {"file": ")" +
         kCharacter + R"(", "animation": )" + animation + R"(,
                                      "sdf": {"voxel_size": 0.01, "cap_holes": true}}}}]})";
}

TEST(Character, ReducedDrapeRunsCleanAndReportsItsFields) {
  const fs::path dir = temp_dir();
  const fs::path path = write(dir / "s.json", scene());
  const auto r = run_weft("run " + path.string() + " -o " + (dir / "out").string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find("warning"), std::string::npos) << r.output;  // cap_holes closed the figure
  const nlohmann::json log = nlohmann::json::parse(std::ifstream(dir / "out" / "run.json"));
  const auto& frames = log["frames"];
  ASSERT_EQ(frames.size(), 10u);
  EXPECT_GT(frames[0]["sdf_builds"].get<int>(), 0);  // both samples of the first interval, at load
  int builds = 0;
  double closest = 1.0;
  for (const auto& f : frames) {
    EXPECT_EQ(f["penetrating_vertices"].get<int>(), 0) << "frame " << f["frame"];
    EXPECT_GT(f["sdf_voxels"].get<long long>(), 0) << "frame " << f["frame"];
    builds += f["sdf_builds"].get<int>();
    closest = std::min(closest, f["min_obstacle_distance"].get<double>());
  }
  // One new sample per frame for the parts near the kerchief, plus rebuilds when the reach grows: at most 3
  // builds per part and frame (6 parts).
  EXPECT_LE(builds, 3 * 6 * 10);
  EXPECT_LT(closest, 0.002);  // it landed: resting cloth sits in the 0.64 mm band (twice cotton's thickness)
}

TEST(Character, SameCacheWhateverTheThreadCount) {
  const fs::path dir = temp_dir();
  const fs::path path = write(dir / "s.json", scene());
  for (const char* threads : {"1", "2"})
    ASSERT_EQ(run_weft("run " + path.string() + " -o " + (dir / threads).string() + " --quiet --threads " + threads)
                  .exit_code,
              0);
  weft::cache::Hdf5Reader one((dir / "1" / "cache.h5").string()), two((dir / "2" / "cache.h5").string());
  ASSERT_EQ(one.frame_count(), two.frame_count());
  for (int k = 0; k < one.frame_count(); ++k) {
    const weft::Vec3s a = one.positions(0, k), b = two.positions(0, k);
    for (size_t i = 0; i < a.size(); ++i) ASSERT_TRUE(a[i] == b[i]) << "frame " << k << " vertex " << i;  // bitwise
  }
}

TEST(Character, UnknownAnimationIsAnInputErrorListingTheNames) {
  const fs::path dir = temp_dir();
  const fs::path path = write(dir / "s.json", scene(R"({"name": "Walk"})"));
  const auto r = run_weft("check " + path.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("/obstacles/0/shape/mesh/animation"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("'Walk' not found"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Epileptisch"), std::string::npos) << r.output;
}

}  // namespace
