// Mesh obstacle shapes: sequences of files, the sdf keys, open-mesh warnings and located errors.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "test_util.hpp"
#include "weft/core/error.hpp"
#include "weft/scene/load.hpp"
#include "weft/scene/mesh_topology.hpp"

namespace weft::scene {
namespace {

// A tetrahedron (closed) lifted by `y` m.
std::string tetra_obj(double y) {
  char text[512];
  std::snprintf(text, sizeof text, "v 0 %g 0\nv 1 %g 0\nv 0 %g 1\nv 0 %g 0\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n", y, y,
                y, y + 1.0);
  return text;
}

std::string scene_with_mesh(const std::string& mesh) {
  return R"({"frames": {"start": 1, "end": 3},
    "cloths": [{"name": "c", "mesh": {"grid": {"size": [0.1, 0.1], "resolution": [2, 2]}},
                "material": {"preset": "cotton"}}],
    "obstacles": [{"name": "body", "transform": {"scale": 2.0}, "shape": {"mesh": )" +
         mesh + "}}]}";
}

Scene load_in(const std::string& dir, const std::string& text) {
  test::write_file(dir + "/scene.json", text);
  return load_scene(dir + "/scene.json");
}

TEST(MeshObstacle, SequenceReadsOneFilePerFrameScaled) {
  const std::string dir = test::fresh_temp_dir();
  for (int f = 1; f <= 3; ++f)
    test::write_file(dir + "/seq/body." + std::to_string(1000 + f).substr(1) + ".obj", tetra_obj(0.1 * f));
  const Scene s = load_in(dir, scene_with_mesh(R"({"pattern": "seq/body.%03d.obj", "sdf": {"voxel_size": 0.01}})"));
  const Shape& shape = s.obstacles[0].shape;
  ASSERT_EQ(shape.sequence.size(), 3u);
  EXPECT_TRUE(shape.is_deforming());
  EXPECT_EQ(shape.file, "seq/body.%03d.obj");
  EXPECT_DOUBLE_EQ(shape.voxel_size, 0.01);
  EXPECT_DOUBLE_EQ(shape.half_width, 0.0);  // derived later from the cloth
  // Scale 2 applies to every frame: frame 3 lifts the first vertex to 2 * 0.3 m; assimp stores float (6e-8 rel).
  EXPECT_TRUE(test::is_near(shape.sequence[2][0].y(), 0.6, 0.0, 1e-7));
  EXPECT_TRUE(s.warnings.empty());
}

TEST(MeshObstacle, SequenceWithAMissingFrameIsAnIoErrorNamingIt) {
  const std::string dir = test::fresh_temp_dir();
  test::write_file(dir + "/body.1.obj", tetra_obj(0.0));
  test::write_file(dir + "/body.2.obj", tetra_obj(0.0));
  try {
    load_in(dir, scene_with_mesh(R"({"pattern": "body.%d.obj"})"));
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("/obstacles/0/shape/mesh/pattern"), std::string::npos) << m;
    EXPECT_NE(m.find("frame 3"), std::string::npos) << m;
    EXPECT_NE(m.find("body.3.obj"), std::string::npos) << m;
  }
}

TEST(MeshObstacle, SequenceThatChangesTopologyIsAnInputError) {
  const std::string dir = test::fresh_temp_dir();
  test::write_file(dir + "/b1.obj", tetra_obj(0.0));
  test::write_file(dir + "/b2.obj", tetra_obj(0.0));
  test::write_file(dir + "/b3.obj", "v 0 0 0\nv 1 0 0\nv 0 0 1\nf 1 2 3\n");
  try {
    load_in(dir, scene_with_mesh(R"({"pattern": "b%d.obj"})"));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("a sequence keeps its topology"), std::string::npos) << e.what();
  }
}

TEST(MeshObstacle, PatternNeedsExactlyOneFrameNumber) {
  const std::string dir = test::fresh_temp_dir();
  for (const char* bad : {R"("body.obj")", R"("body.%d.%d.obj")", R"("body.%s.obj")"}) {
    try {
      load_in(dir, scene_with_mesh(std::string(R"({"pattern": )") + bad + "}"));
      FAIL() << "expected InputError for " << bad;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("one frame number field"), std::string::npos) << e.what();
    }
  }
}

TEST(MeshObstacle, FileAndPatternTogetherAreAnError) {
  const std::string dir = test::fresh_temp_dir();
  test::write_file(dir + "/t.obj", tetra_obj(0.0));
  EXPECT_THROW(load_in(dir, scene_with_mesh(R"({"file": "t.obj", "pattern": "t%d.obj"})")), InputError);
  EXPECT_NO_THROW(load_in(dir, scene_with_mesh(R"({"file": "t.obj"})")));  // the rest of the scene is fine
}

TEST(MeshObstacle, OpenMeshGivesALocatedWarning) {
  const std::string dir = test::fresh_temp_dir();
  test::write_file(dir + "/open.obj", "v 0 0 0\nv 1 0 0\nv 0 0 1\nf 1 2 3\n");
  const Scene s = load_in(dir, scene_with_mesh(R"({"file": "open.obj"})"));
  ASSERT_EQ(s.warnings.size(), 1u);
  const std::string& w = s.warnings[0];
  EXPECT_NE(w.find("scene.json:"), std::string::npos) << w;
  EXPECT_NE(w.find("/obstacles/0/shape/mesh/file"), std::string::npos) << w;
  EXPECT_NE(w.find("warning: mesh 'open.obj' is not closed (3 boundary"), std::string::npos) << w;
}

TEST(MeshObstacle, SdfKeysAreChecked) {
  const std::string dir = test::fresh_temp_dir();
  test::write_file(dir + "/t.obj", tetra_obj(0.0));
  EXPECT_NO_THROW(load_in(dir, scene_with_mesh(R"({"file": "t.obj", "sdf": {"voxel_size": 0.01, "half_width": 4}})")));
  EXPECT_THROW(load_in(dir, scene_with_mesh(R"({"file": "t.obj", "sdf": {"voxel_size": 0}})")), InputError);
  EXPECT_THROW(load_in(dir, scene_with_mesh(R"({"file": "t.obj", "sdf": {"half_width": 0.5}})")), InputError);
  EXPECT_THROW(load_in(dir, scene_with_mesh(R"({"file": "t.obj", "voxel_size": 0.01})")), InputError);  // moved
}

}  // namespace
}  // namespace weft::scene

namespace weft::scene {
namespace {

TEST(MeshObstacle, CapHolesClosesAnOpenBoxWithAFan) {
  // A unit cube without its top face: one boundary loop of 4 edges, capped by 4 triangles around its centre.
  const std::string dir = test::fresh_temp_dir();
  test::write_file(dir + "/cup.obj",
                   "v 0 0 0\nv 1 0 0\nv 1 0 1\nv 0 0 1\nv 0 1 0\nv 1 1 0\nv 1 1 1\nv 0 1 1\n"
                   "f 1 2 3 4\nf 1 5 6 2\nf 2 6 7 3\nf 3 7 8 4\nf 4 8 5 1\n");
  const Scene open = load_in(dir, scene_with_mesh(R"({"file": "cup.obj"})"));
  ASSERT_EQ(open.warnings.size(), 1u);
  EXPECT_NE(open.warnings[0].find("cap_holes"), std::string::npos) << open.warnings[0];
  const Scene s = load_in(dir, scene_with_mesh(R"({"file": "cup.obj", "sdf": {"cap_holes": true}})"));
  EXPECT_TRUE(s.warnings.empty()) << s.warnings[0];
  const Shape& shape = s.obstacles[0].shape;
  ASSERT_EQ(shape.cap_loops.size(), 1u);
  EXPECT_EQ(shape.cap_loops[0].size(), 4u);
  EXPECT_EQ(shape.triangles.size(), 10u + 4u);
  ASSERT_EQ(shape.vertices.size(), 9u);
  // The cap vertex is the mean of the top corners, scaled by 2 like every vertex: exact in binary.
  EXPECT_EQ(shape.vertices[8], Vec3(1.0, 2.0, 1.0));
  EXPECT_TRUE(count_edge_uses(shape.triangles).is_closed());
}

}  // namespace
}  // namespace weft::scene
