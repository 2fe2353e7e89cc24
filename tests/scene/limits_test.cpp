// Scene limits checked before anything large is allocated or any loop runs: frame numbers and counts, substeps per
// frame, input files that are not regular files.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "test_util.hpp"
#include "weft/core/error.hpp"
#include "weft/core/json_reader.hpp"
#include "weft/scene/load.hpp"
#include "weft/scene/memory_estimate.hpp"
#include "weft/scene/read_text_file.hpp"

namespace weft::scene {
namespace {

constexpr const char* kPath = "scenes/x.json";

// The message of the error of kind E that loading `text` throws, or a note that it threw none.
template <class E = InputError>
std::string error_of(const std::string& text, const std::string& base_dir = ".") {
  try {
    load_scene_text(text, kPath, base_dir);
  } catch (const E& e) {
    return e.what();
  }
  return "(no error of the expected kind)";
}

// A one-cloth scene with `frames` as the value of "frames" and `solver` as that of "solver".
std::string scene_with(const std::string& frames, const std::string& solver = "{}",
                       const std::string& mesh = R"({"grid": {"size": [1, 1], "resolution": [4, 4]}})") {
  return R"({"frames": )" + frames + R"(, "solver": )" + solver + R"(, "cloths": [{"name": "c", "mesh": )" + mesh +
         R"(, "material": {"preset": "cotton"}}]})";
}

TEST(SceneLimits, FrameNumbersNearIntMaxAreRefusedAtStart) {
  // Frames up to 2^31 - 1 made the run's ++f overflow after the last frame, and it never ended.
  EXPECT_EQ(error_of(scene_with(R"({"start": 2147483640, "end": 2147483647})")),
            "scenes/x.json:1:22: /frames/start: expected an integer in [-10000000, 9999999], got 2147483640");
  EXPECT_EQ(error_of(scene_with(R"({"start": -2147483648, "end": 10})")),
            "scenes/x.json:1:22: /frames/start: expected an integer in [-10000000, 9999999], got -2147483648");
}

TEST(SceneLimits, EndIsBoundedByTheFrameCountAndTheFrameNumbers) {
  EXPECT_EQ(error_of(scene_with(R"({"start": 0, "end": 1000001})")),
            "scenes/x.json:1:32: /frames/end: expected an integer in [1, 1000000] (after start 0, at most 1000000 "
            "frames, frame numbers within +-10000000), got 1000001");
  EXPECT_EQ(error_of(scene_with(R"({"start": 9999990, "end": 9999990})")),
            "scenes/x.json:1:38: /frames/end: expected an integer in [9999991, 10000000] (after start 9999990, at "
            "most 1000000 frames, frame numbers within +-10000000), got 9999990");
  EXPECT_EQ(
      error_of(scene_with(R"({"end": 2147483647})")),
      "scenes/x.json:1:20: /frames/end: expected an integer in [2, 1000001] (after start 1, at most 1000000 frames, "
      "frame numbers within +-10000000), got 2147483647");
}

TEST(SceneLimits, TheLargestFramesAndCountsAreAccepted) {
  const Scene top = load_scene_text(scene_with(R"({"start": 9999999, "end": 10000000})"), kPath, ".");
  EXPECT_EQ(top.frames.end, 10000000);
  const Scene longest = load_scene_text(scene_with(R"({"start": -10000000, "end": -9000000})"), kPath, ".");
  EXPECT_EQ(longest.frames.end - longest.frames.start, 1000000);
}

TEST(SceneLimits, FpsOutsideItsRangeIsRefused) {
  // fps 1e-300 planned 4.4e305 substeps per frame, and the run never ended.
  EXPECT_EQ(error_of(scene_with(R"({"end": 3, "fps": 1e-300})")),
            "scenes/x.json:1:30: /frames/fps: expected a number in [0.001, 1e+05], got 1e-300");
  EXPECT_EQ(error_of(scene_with(R"({"end": 3, "fps": 1e6})")),
            "scenes/x.json:1:30: /frames/fps: expected a number in [0.001, 1e+05], got 1e6");
}

TEST(SceneLimits, TooManySubstepsPerFrameNamesTheKeyThatAskedForThem) {
  // At the slowest fps a frame lasts 1000 s: 1e10 steps of dt_max 1e-7 s.
  EXPECT_EQ(error_of(scene_with(R"({"end": 3, "fps": 0.001})", R"({"dt_max": 1e-7, "dt_min": 1e-8})")),
            "scenes/x.json:1:59: /solver/dt_max: a frame of 1e+03 s at solver.dt_max 1e-07 s takes at least 1e+10 "
            "substeps; at most 1000000 per frame are allowed (raise fps or dt_max)");
  // With the default dt_max (1/240 s) the slowest fps takes 240000 steps: allowed; the key named is fps.
  EXPECT_EQ(load_scene_text(scene_with(R"({"end": 3, "fps": 0.001})"), kPath, ".").frames.fps, 0.001);
  // Exactly the limit passes, twice it does not.
  EXPECT_EQ(
      load_scene_text(scene_with(R"({"end": 3, "fps": 0.001})", R"({"dt_max": 1e-3, "dt_min": 1e-9})"), kPath, ".")
          .solver.dt_max,
      1e-3);
  EXPECT_EQ(error_of(scene_with(R"({"end": 3, "fps": 0.002})", R"({"dt_max": 2.5e-4, "dt_min": 1e-9})")),
            "scenes/x.json:1:59: /solver/dt_max: a frame of 500 s at solver.dt_max 0.00025 s takes at least 2e+06 "
            "substeps; at most 1000000 per frame are allowed (raise fps or dt_max)");
}

TEST(SceneLimits, AFifoSceneIsRefusedBeforeItIsOpened) {
  const std::string fifo = test::fresh_temp_dir() + "/scene.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // open() of a FIFO without a writer blocks: without the stat() first this test would hang.
  try {
    load_scene(fifo);
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), fifo + ": cannot read scene: is a FIFO (named pipe); only regular files are read");
  }
}

TEST(SceneLimits, ADeviceSceneIsRefused) {
  try {
    read_text_file("/dev/zero", "scene");
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()),
              "/dev/zero: cannot read scene: is a character device; only regular files are read");
  }
}

TEST(SceneLimits, ASceneFileOverItsCapIsRefusedByItsSize) {
  const std::string path = test::fresh_temp_dir() + "/big.json";
  test::write_file(path, std::string(2048, ' ') + "{}");
  try {
    read_text_file(path, "scene", 1024);
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ": cannot read scene: it has 2 KiB, more than the 1 KiB weft reads for a scene");
  }
}

TEST(SceneLimits, AFifoMeshIsRefusedAtItsFileKey) {
  const std::string dir = test::fresh_temp_dir();
  ASSERT_EQ(::mkfifo((dir + "/cloth.obj").c_str(), 0600), 0);
  EXPECT_EQ(error_of<IoError>(scene_with(R"({"end": 3})", "{}", R"({"file": "cloth.obj"})"), dir),
            "scenes/x.json:1:80: /cloths/0/mesh/file: cannot read mesh 'cloth.obj' (" + dir +
                "/cloth.obj): is a FIFO (named pipe); only regular files are read");
}

// Sets WEFT_MAX_MEMORY for the test's lifetime, so that the refusals do not depend on the machine.
class ScopedMemoryLimit {
 public:
  explicit ScopedMemoryLimit(const char* limit) { ::setenv("WEFT_MAX_MEMORY", limit, 1); }
  ~ScopedMemoryLimit() { ::unsetenv("WEFT_MAX_MEMORY"); }
  ScopedMemoryLimit(const ScopedMemoryLimit&) = delete;
  ScopedMemoryLimit& operator=(const ScopedMemoryLimit&) = delete;
};

TEST(SceneLimits, AGridThatWouldNotFitInMemoryIsRefusedAtItsResolution) {
  const ScopedMemoryLimit limit("1G");
  // 2^24 vertices, the grid limit: about 204 GiB with self-collision (on by default), refused before a byte of it is
  // allocated.
  EXPECT_EQ(error_of(scene_with(R"({"end": 3})", "{}", R"({"grid": {"size": [1, 1], "resolution": [4096, 4096]}})")),
            "scenes/x.json:1:111: /cloths/0/mesh/grid/resolution: this scene needs about 204 GiB of memory (this "
            "cloth, 16777216 vertices and 33538050 triangles with self-collision: about 204 GiB), more than the 1 GiB "
            "of WEFT_MAX_MEMORY");
  // Self-collision costs more per vertex; the estimate says so.
  const std::string self = error_of(scene_with(R"({"end": 3})", R"({"self_collision": true})",
                                               R"({"grid": {"size": [1, 1], "resolution": [400, 400]}})"));
  EXPECT_NE(self.find("(this cloth, 160000 vertices and 318402 triangles with self-collision: about 1.93 GiB)"),
            std::string::npos)
      << self;
  // 200 x 200 fits (about 530 MB).
  const Scene fits = load_scene_text(
      scene_with(R"({"end": 3})", "{}", R"({"grid": {"size": [1, 1], "resolution": [200, 200]}})"), kPath, ".");
  EXPECT_EQ(fits.cloths[0].positions.size(), 40000u);
}

TEST(SceneLimits, TheEstimateFollowsTheMeasuredCostPerElement) {
  // The figures of memory_estimate.hpp: 300 x 300 measured 1115 MB without and 1198 MB with self-collision.
  const double v = 90000, t = 2 * 299 * 299;
  EXPECT_TRUE(test::is_near(kBaseRunBytes + cloth_memory_bytes(v, t, false), 1115e6, 0.0, 0.1));
  EXPECT_TRUE(test::is_near(kBaseRunBytes + cloth_memory_bytes(v, t, true), 1198e6, 0.0, 0.1));
  // A 1 m^2 surface at 1 cm voxels, 3 each side: 10^4 cells across times a band of 6.
  EXPECT_TRUE(test::is_near(sdf_voxels(1.0, 0.01, 3.0), 6e4, 0.0, 1e-12));
}

TEST(SceneLimits, AMeshWhoseImportWouldNotFitIsRefusedBeforeItIsRead) {
  const ScopedMemoryLimit limit("60M");
  const std::string dir = test::fresh_temp_dir();
  // 1 MiB of comments: importing it is estimated at 20 MiB, which with the 48 MiB base passes 60 MiB. The file
  // is not read, so its content does not matter.
  test::write_file(dir + "/cloth.obj", std::string(1 << 20, '#'));
  EXPECT_EQ(error_of(scene_with(R"({"end": 3})", "{}", R"({"file": "cloth.obj"})"), dir),
            "scenes/x.json:1:80: /cloths/0/mesh/file: mesh 'cloth.obj': this scene needs about 67.7 MiB of memory "
            "(importing this file of 1 MiB takes about 20 MiB), more than the 60 MiB of WEFT_MAX_MEMORY");
}

TEST(SceneLimits, AFineDistanceFieldIsRefusedAtItsVoxelSize) {
  const ScopedMemoryLimit limit("1G");
  const std::string dir = test::fresh_temp_dir();
  // A unit tetrahedron (2.37 m^2) at 0.1 mm voxels: 2.37e8 cells times a band of 6.
  test::write_file(dir + "/box.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  const std::string text = R"({"frames": {"end": 3}, "cloths": [{"name": "c", "mesh": {"grid": {"size": [1, 1],
    "resolution": [4, 4]}}, "material": {"preset": "cotton"}}], "obstacles": [{"name": "b", "shape": {"mesh":
    {"file": "box.obj", "sdf": {"voxel_size": 1e-4}}}}]})";
  const std::string message = error_of(text, dir);
  EXPECT_NE(message.find("scenes/x.json:3:47: /obstacles/0/shape/mesh/sdf/voxel_size: this scene needs about "),
            std::string::npos)
      << message;
  EXPECT_NE(message.find("(this obstacle, 4 vertices, 4 triangles and a distance field of about 1.42e+09 voxels: about "
                         "13.2 GiB), more than the 1 GiB"),
            std::string::npos)
      << message;
}

TEST(SceneLimits, ABadMemoryLimitIsNamed) {
  const ScopedMemoryLimit limit("8GB");
  EXPECT_EQ(error_of(scene_with(R"({"end": 3})")),
            "WEFT_MAX_MEMORY: expected a number of bytes > 0, optionally with a K, M, G or T suffix (e.g. 8G), got "
            "'8GB'");
}

TEST(SceneLimits, AHugeUnknownKeyIsNeitherComparedInFullNorEchoed) {
  // The edit distance of a 1 MiB key to each known key would take a 1 MiB x 12 table each; the length difference
  // already rules them out.
  const std::string key(1 << 20, 'x');
  EXPECT_EQ(weft::closest_match(key, {"frames", "cloths"}), std::nullopt);
  EXPECT_EQ(weft::closest_match("fsp", {"frames", "fps"}), std::optional<std::string>("fps"));
  const std::string message = error_of(R"({"frames": {"end": 3}, ")" + key + R"(": 1, "cloths": []})");
  EXPECT_EQ(message,
            "scenes/x.json:1:24: /" + std::string(57, 'x') +
                "... (1048576 characters): unknown key; expected one of 'version', 'frames', 'gravity', 'air', "
                "'solver', 'cloths', 'obstacles', 'sticky_zones' or 'output'");
}

TEST(SceneLimits, APinOnVertexZeroPinsTheObjFilesFirstVertex) {
  const std::string dir = test::fresh_temp_dir();
  // The faces use the file's last vertex first: assimp alone numbered (0, 0, 1) as vertex 0.
  test::write_file(dir + "/sheet.obj", "v 0 0 0\nv 1 0 0\nv 1 0 1\nv 0 0 1\nf 4 3 1\nf 3 2 1\n");
  const std::string text = R"({"frames": {"end": 3}, "cloths": [{"name": "c", "mesh": {"file": "sheet.obj"},
    "material": {"preset": "cotton"}, "pins": [{"vertices": [0]}]}]})";
  const Scene scene = load_scene_text(text, kPath, dir);
  const Cloth& cloth = scene.cloths[0];
  ASSERT_EQ(cloth.pins[0].vertices, std::vector<int>{0});
  EXPECT_EQ(cloth.positions[0], Vec3(0, 0, 0));
  EXPECT_EQ(cloth.positions[3], Vec3(0, 0, 1));
}

TEST(SceneLimits, ANameTooLongForAFileNameIsRefusedAtLoad) {
  const std::string text =
      R"({"frames": {"end": 3}, "cloths": [{"name": ")" + std::string(241, 'n') +
      R"(", "mesh": {"grid": {"size": [1, 1], "resolution": [4, 4]}}, "material": {"preset": "cotton"}}]})";
  EXPECT_EQ(error_of(text),
            "scenes/x.json:1:44: /cloths/0/name: expected a name of at most 240 characters (it names "
            "files such as <name>.<frame>.obj), got 241 characters");
  const std::string longest =
      R"({"frames": {"end": 3}, "cloths": [{"name": ")" + std::string(240, 'n') +
      R"(", "mesh": {"grid": {"size": [1, 1], "resolution": [4, 4]}}, "material": {"preset": "cotton"}}]})";
  EXPECT_EQ(load_scene_text(longest, kPath, ".").cloths[0].name.size(), 240u);
}

TEST(SceneLimits, SizesTooLargeOrTooSmallForArithmeticAreLocatedRangeErrors) {
  // Before: "/cloths/0/mesh: cloth 'c': triangle 0 has zero area", without line:column or the key.
  EXPECT_EQ(error_of(scene_with(R"({"end": 3})", "{}", R"({"grid": {"size": [1e308, 1e308], "resolution": [4, 4]}})")),
            "scenes/x.json:1:89: /cloths/0/mesh/grid/size: expected a cloth within 1e+06 m of the origin on each axis, "
            "got vertex 0 at (-5e+307, 0, -5e+307)");
  EXPECT_EQ(
      error_of(scene_with(R"({"end": 3})", "{}", R"({"grid": {"size": [1e-300, 1e-300], "resolution": [4, 4]}})")),
      "scenes/x.json:1:89: /cloths/0/mesh/grid/size: expected a size at which every triangle has an area > 0 "
      "m^2, got triangle 0 (vertices 0, 5, 1) with area 0 m^2");
  const std::string scaled = R"({"frames": {"end": 3}, "cloths": [{"name": "c", "mesh": {"grid": {"size": [1, 1],
    "resolution": [4, 4]}}, "transform": {"scale": 1e300}, "material": {"preset": "cotton"}}]})";
  EXPECT_EQ(error_of(scaled),
            "scenes/x.json:2:52: /cloths/0/transform/scale: expected a cloth within 1e+06 m of the "
            "origin on each axis, got vertex 0 at (-5e+299, 0, -5e+299)");
}

}  // namespace
}  // namespace weft::scene
