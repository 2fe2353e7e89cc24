#include "weft/scene/load.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "test_util.hpp"
#include "weft/core/error.hpp"
#include "weft/scene/presets.hpp"

namespace weft::scene {
namespace {

using test::is_near;

// Values parsed from the text, copied, or scaled by a power of two are exact and compared with ==; values that
// went through arithmetic are compared with the tolerances below.

// Positions go through one scale, one quaternion rotation and one translation of O(1) values: each step
// rounds at 1.1e-16 relative, so 1e-14 m absolute (for coordinates up to ~5 m) with 1e-14 relative is ample.
constexpr double kPosAbs = 1e-14;  // m
constexpr double kPosRel = 1e-14;
// Material numbers are copied or computed with one division: 4 ulp relative.
constexpr double kMatRel = 1e-15;

const char* kFullScene = R"({
  "version": 1,
  "frames": {"start": 0, "end": 10, "fps": 30},
  "gravity": [0, -9.8, 0.5],
  "solver": {"dt_max": 0.002, "cg_max_iterations": 50, "self_collision": false},
  "cloths": [
    {
      "name": "sheet",
      "mesh": {"grid": {"size": [2, 1], "resolution": [3, 2]}},
      "transform": {"translate": [1, 2, 3], "rotate": [0, 90, 0], "scale": 2},
      "material": {"preset": "cotton", "density": 0.2},
      "pins": [
        {"vertices": [2, 0, 2]},
        {"box": {"min": [1.5, 1, 0], "max": [2.5, 3, 10]},
         "motion": [{"time": 1, "translate": [0, 1, 0]}, {"time": 0.5, "rotate": [0, 0, 45]}]}
      ]
    },
    {
      "name": "patch-2.b",
      "mesh": {"grid": {"size": [1, 1], "resolution": [2, 2]}},
      "material": {"density": 0.1, "stretch_stiffness": 100, "shear_stiffness": 40,
                   "bending_stiffness": 1e-6, "thickness": 0.001, "friction": 0.5}
    }
  ],
  "obstacles": [
    {"name": "ball", "shape": {"sphere": {"radius": 0.5}}, "transform": {"translate": [0, 1, 0], "scale": 2},
     "friction": 0.4, "tau": 0.01, "motion": [{"time": 0}, {"time": 2, "translate": [1, 0, 0]}]},
    {"name": "floor", "shape": {"plane": {}}},
    {"name": "crate", "shape": {"box": {"size": [1, 2, 3]}}, "transform": {"rotate": [0, 0, 90], "scale": 0.5}}
  ],
  "output": {"dir": "out/test", "obj": true}
})";

TEST(LoadScene, FullSceneResolvesFramesGravitySolverAndOutput) {
  const Scene s = load_scene_text(kFullScene, "scenes/full.json", ".");
  EXPECT_EQ(s.path, "scenes/full.json");
  EXPECT_EQ(s.frames.start, 0);
  EXPECT_EQ(s.frames.end, 10);
  EXPECT_EQ(s.frames.fps, 30.0);  // read exactly: an integer literal
  EXPECT_EQ(s.gravity, Vec3(0, -9.8, 0.5));
  EXPECT_EQ(s.solver.dt_max, 0.002);
  EXPECT_EQ(s.solver.cg_max_iterations, 50);
  const Solver defaults;
  EXPECT_EQ(s.solver.dt_min, defaults.dt_min);
  EXPECT_EQ(s.solver.strain_limit, defaults.strain_limit);
  EXPECT_EQ(s.solver.cfl, defaults.cfl);
  EXPECT_EQ(s.solver.cg_tolerance, defaults.cg_tolerance);
  EXPECT_EQ(s.solver.strain_iterations, defaults.strain_iterations);
  EXPECT_EQ(s.output.dir, "out/test");
  EXPECT_TRUE(s.output.hdf5);
  EXPECT_TRUE(s.output.obj);
}

TEST(LoadScene, FullSceneGridIsTransformedIntoWorldSpace) {
  const Scene s = load_scene_text(kFullScene, "scenes/full.json", ".");
  ASSERT_EQ(s.cloths.size(), 2u);
  const Cloth& c = s.cloths[0];
  EXPECT_EQ(c.name, "sheet");
  EXPECT_EQ(c.pointer, "/cloths/0");
  EXPECT_EQ(c.source, "grid 3x2");
  // Local grid (-1..1, 0, -0.5..0.5), scaled by 2, turned 90 degrees about +y ((x, y, z) -> (z, y, -x)),
  // moved by (1, 2, 3).
  const Vec3 expected[6] = {{0, 2, 5}, {0, 2, 3}, {0, 2, 1}, {2, 2, 5}, {2, 2, 3}, {2, 2, 1}};
  ASSERT_EQ(c.positions.size(), 6u);
  for (int v = 0; v < 6; ++v) EXPECT_TRUE(is_near(c.positions[v], expected[v], kPosAbs, kPosRel)) << v;
  const Tris triangles = {{0, 4, 1}, {0, 3, 4}, {1, 4, 2}, {2, 4, 5}};
  EXPECT_EQ(c.triangles, triangles);
  EXPECT_TRUE(is_near(c.warp_direction, Vec3(0, 0, -1), kPosAbs, kPosRel));
  // A rotation about y keeps the grid facing +y.
  for (const Tri& t : c.triangles) {
    const Vec3 n = (c.positions[t[1]] - c.positions[t[0]]).cross(c.positions[t[2]] - c.positions[t[0]]);
    EXPECT_GT(n.y(), 0.0);
    EXPECT_TRUE(is_near(n.normalized(), Vec3::UnitY(), kPosAbs, kPosRel));
  }
}

TEST(LoadScene, FullSceneMaterialsApplyPresetOverridesAndDefaults) {
  const Scene s = load_scene_text(kFullScene, "scenes/full.json", ".");
  const Material& m = s.cloths[0].material;
  EXPECT_EQ(m.preset, "cotton");
  EXPECT_EQ(m.density, 0.2);  // the override
  EXPECT_TRUE(is_near(m.stretch_stiffness, 261.1, 0.0, kMatRel));
  EXPECT_TRUE(is_near(m.shear_stiffness, 261.1 / (2.0 * 1.243), 0.0, kMatRel));
  EXPECT_TRUE(is_near(m.bending_stiffness, 1.157e-5, 0.0, kMatRel));
  EXPECT_TRUE(is_near(m.thickness, 0.000318, 0.0, kMatRel));
  EXPECT_EQ(m.damping, kDefaultDamping);
  EXPECT_EQ(m.friction, kDefaultFriction);

  const Material& e = s.cloths[1].material;
  EXPECT_EQ(s.cloths[1].name, "patch-2.b");
  EXPECT_EQ(e.preset, "");
  EXPECT_EQ(e.density, 0.1);
  EXPECT_EQ(e.stretch_stiffness, 100.0);
  EXPECT_EQ(e.shear_stiffness, 40.0);
  EXPECT_EQ(e.bending_stiffness, 1e-6);
  EXPECT_EQ(e.thickness, 0.001);
  EXPECT_EQ(e.damping, kDefaultDamping);
  EXPECT_EQ(e.friction, 0.5);
}

TEST(LoadScene, FullScenePinsSelectSortedUniqueVerticesAndSortMotion) {
  const Scene s = load_scene_text(kFullScene, "scenes/full.json", ".");
  const auto& pins = s.cloths[0].pins;
  ASSERT_EQ(pins.size(), 2u);
  EXPECT_EQ(pins[0].pointer, "/cloths/0/pins/0");
  EXPECT_EQ(pins[0].vertices, (std::vector<int>{0, 2}));
  EXPECT_TRUE(pins[0].motion.is_static());
  EXPECT_EQ(pins[1].pointer, "/cloths/0/pins/1");
  EXPECT_EQ(pins[1].vertices, (std::vector<int>{3, 4, 5}));  // world x = 2 lies in the box, x = 0 does not
  ASSERT_EQ(pins[1].motion.keys.size(), 2u);
  EXPECT_EQ(pins[1].motion.keys[0].time, 0.5);
  EXPECT_EQ(pins[1].motion.keys[0].rotate, Vec3(0, 0, 45));
  EXPECT_EQ(pins[1].motion.keys[0].translate, Vec3::Zero());
  EXPECT_EQ(pins[1].motion.keys[1].time, 1.0);
  EXPECT_EQ(pins[1].motion.keys[1].translate, Vec3(0, 1, 0));
  EXPECT_TRUE(s.cloths[1].pins.empty());
}

TEST(LoadScene, FullSceneObstaclesFoldScaleIntoShapes) {
  const Scene s = load_scene_text(kFullScene, "scenes/full.json", ".");
  ASSERT_EQ(s.obstacles.size(), 3u);
  const Obstacle& ball = s.obstacles[0];
  EXPECT_EQ(ball.name, "ball");
  EXPECT_EQ(ball.pointer, "/obstacles/0");
  EXPECT_EQ(ball.shape.kind, Shape::Kind::kSphere);
  EXPECT_EQ(ball.shape.radius, 1.0);  // 0.5 * 2, exact
  EXPECT_EQ(ball.placement.translation, Vec3(0, 1, 0));
  EXPECT_TRUE(ball.placement.rotation.isApprox(Quat::Identity(), 1e-15));
  EXPECT_EQ(ball.friction, std::optional<double>(0.4));
  EXPECT_EQ(ball.tau, std::optional<double>(0.01));
  ASSERT_EQ(ball.motion.keys.size(), 2u);
  EXPECT_EQ(ball.motion.keys[1].translate, Vec3(1, 0, 0));

  const Obstacle& floor = s.obstacles[1];
  EXPECT_EQ(floor.shape.kind, Shape::Kind::kPlane);
  EXPECT_EQ(floor.friction, std::nullopt);
  EXPECT_EQ(floor.tau, std::nullopt);
  EXPECT_TRUE(floor.motion.is_static());

  const Obstacle& crate = s.obstacles[2];
  EXPECT_EQ(crate.shape.kind, Shape::Kind::kBox);
  EXPECT_EQ(crate.shape.size, Vec3(0.5, 1.0, 1.5));  // halving is exact
  EXPECT_TRUE(is_near(crate.placement.apply(Vec3::UnitX()), Vec3::UnitY(), kPosAbs, kPosRel));
}

TEST(LoadScene, CylinderFoldsScaleIntoRadiusAndHeight) {
  const Scene s = load_scene_text(R"({
    "frames": {"end": 5},
    "cloths": [{"name": "c", "mesh": {"grid": {"size": [1, 1], "resolution": [2, 2]}},
                "material": {"preset": "wool"}}],
    "obstacles": [{"name": "support", "shape": {"cylinder": {"radius": 0.25, "height": 3}},
                   "transform": {"translate": [0, 1, 0], "scale": 0.5}}]
  })",
                                  "scenes/cyl.json", ".");
  ASSERT_EQ(s.obstacles.size(), 1u);
  const Shape& shape = s.obstacles[0].shape;
  EXPECT_EQ(shape.kind, Shape::Kind::kCylinder);
  EXPECT_EQ(shape.radius, 0.125);  // halving is exact
  EXPECT_EQ(shape.height, 1.5);
  EXPECT_EQ(s.obstacles[0].placement.translation, Vec3(0, 1, 0));
}

TEST(LoadScene, MinimalSceneTakesEveryDefault) {
  const Scene s = load_scene_text(R"({
    "frames": {"end": 5},
    "cloths": [{"name": "c", "mesh": {"grid": {"size": [1, 2], "resolution": [2, 3]}},
                "material": {"preset": "wool"}}]
  })",
                                  "some/dir/minimal.json", ".");
  EXPECT_EQ(s.frames.start, 1);
  EXPECT_EQ(s.frames.end, 5);
  EXPECT_EQ(s.frames.fps, 24.0);
  EXPECT_EQ(s.gravity, Vec3(0, -9.81, 0));
  const Solver d;
  EXPECT_EQ(s.solver.dt_max, d.dt_max);
  EXPECT_EQ(s.solver.dt_min, d.dt_min);
  EXPECT_TRUE(s.solver.self_collision);  // a drape that folds needs it (issue 28)
  EXPECT_EQ(s.solver.max_step_displacement, d.max_step_displacement);
  EXPECT_EQ(s.solver.cg_max_iterations, d.cg_max_iterations);
  EXPECT_EQ(s.output.dir, "out/minimal");
  EXPECT_TRUE(s.output.hdf5);
  EXPECT_FALSE(s.output.obj);
  EXPECT_TRUE(s.obstacles.empty());
  const Cloth& c = s.cloths.at(0);
  EXPECT_TRUE(c.pins.empty());
  EXPECT_EQ(c.warp_direction, Vec3::UnitX());
  // No transform: the local grid itself.
  EXPECT_TRUE(is_near(c.positions.at(5), Vec3(0.5, 0, 1), kPosAbs, kPosRel));
  EXPECT_EQ(c.material.preset, "wool");
  EXPECT_TRUE(is_near(c.material.density, 0.2348, 0.0, kMatRel));
}

TEST(LoadScene, ReadsFilesAndResolvesAssetsAgainstTheSceneFolder) {
  const std::string dir = test::fresh_temp_dir();
  test::write_file(dir + "/scenes/assets/quad.obj", "v 0 0 0\nv 1 0 0\nv 1 0 1\nv 0 0 1\nf 1 4 3 2\n");
  test::write_file(dir + "/scenes/quad_scene.json", R"({
    "frames": {"end": 2},
    "cloths": [{"name": "q", "mesh": {"file": "assets/quad.obj"}, "transform": {"translate": [0, 1, 0]},
                "material": {"preset": "polyester"}, "pins": [{"vertices": [0]}]}]
  })");
  const Scene s = load_scene(dir + "/scenes/quad_scene.json");
  const Cloth& c = s.cloths.at(0);
  EXPECT_EQ(c.source, "assets/quad.obj");
  EXPECT_EQ(c.positions.size(), 4u);
  EXPECT_EQ(c.triangles.size(), 2u);
  for (const Vec3& x : c.positions) EXPECT_EQ(x.y(), 1.0);  // 0 + 1, exact
  EXPECT_EQ(s.output.dir, "out/quad_scene");
}

TEST(LoadScene, MissingSceneFileIsAnIoError) {
  const std::string path = test::fresh_temp_dir() + "/absent.json";
  try {
    load_scene(path);
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": cannot read scene: No such file or directory");
  }
}

TEST(LoadScene, SphereDrapeSceneIsAsDocumented) {
  const Scene s = load_scene(WEFT_SOURCE_DIR "/scenes/sphere_drape.json");
  EXPECT_EQ(s.frames.start, 1);
  EXPECT_EQ(s.frames.end, 48);
  EXPECT_EQ(s.frames.fps, 24.0);
  ASSERT_EQ(s.cloths.size(), 1u);
  const Cloth& sheet = s.cloths[0];
  EXPECT_EQ(sheet.source, "grid 64x64");
  EXPECT_EQ(sheet.material.preset, "cotton");
  ASSERT_EQ(sheet.positions.size(), 64u * 64u);
  Vec3 lo = sheet.positions[0], hi = lo;
  for (const Vec3& x : sheet.positions) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  EXPECT_TRUE(is_near(lo, Vec3(-1, 1.5, -1), kPosAbs, kPosRel));
  EXPECT_TRUE(is_near(hi, Vec3(1, 1.5, 1), kPosAbs, kPosRel));
  ASSERT_EQ(s.obstacles.size(), 2u);
  const Obstacle* sphere = nullptr;
  const Obstacle* ground = nullptr;
  for (const Obstacle& o : s.obstacles) {
    if (o.shape.kind == Shape::Kind::kSphere) sphere = &o;
    if (o.shape.kind == Shape::Kind::kPlane) ground = &o;
  }
  ASSERT_NE(sphere, nullptr);
  ASSERT_NE(ground, nullptr);
  EXPECT_EQ(sphere->shape.radius, 0.5);
  EXPECT_EQ(sphere->placement.translation, Vec3(0, 0.5, 0));
  // The sheet starts 0.5 m above the top of the sphere.
  EXPECT_TRUE(is_near(lo.y() - (sphere->placement.translation.y() + sphere->shape.radius), 0.5, kPosAbs, kPosRel));
  EXPECT_EQ(ground->placement.translation, Vec3::Zero());
  EXPECT_TRUE(ground->placement.rotation.isApprox(Quat::Identity(), 1e-15));
  EXPECT_EQ(s.output.dir, "out/sphere_drape");
  EXPECT_TRUE(s.output.hdf5);
  EXPECT_TRUE(s.output.obj);
}

TEST(LoadScene, EverySceneInTheRepositoryLoads) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(WEFT_SOURCE_DIR "/scenes")) {
    if (entry.path().extension() != ".json") continue;
    ++count;
    EXPECT_NO_THROW(load_scene(entry.path().string())) << entry.path();
  }
  EXPECT_GE(count, 1);  // at least sphere_drape.json: proves the loop ran
}

}  // namespace
}  // namespace weft::scene
