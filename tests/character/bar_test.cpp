#include <gtest/gtest.h>

#include "gltf_bar.hpp"
#include "test_util.hpp"
#include "weft/character/skinned_mesh.hpp"

namespace weft::character {
namespace {

using test::bent_bar;
using test::is_near;

// The file stores positions and the 45 degree quaternion as floats: coordinates 0, +-0.1, 0.5, 1, 1.5, 2 are
// exact or within 1.5e-9 m, and sqrt(0.5) within 6e-8 relative, which the 1 m lever of the tip turns into < 1e-7 m.
constexpr double kAbs = 1e-6;  // m
constexpr double kRel = 1e-6;

std::string write_bar(const test::BarOptions& options = {}) {
  const std::string path = test::fresh_temp_dir() + "/bar.gltf";
  test::write_file(path, test::bar_gltf(options));
  return path;
}

AnimationChoice named(const std::string& name, double offset = 0.0, double speed = 1.0) {
  AnimationChoice choice;
  choice.name = name;
  choice.offset = offset;
  choice.speed = speed;
  return choice;
}

// Expects every welded vertex at the bar's closed form for a tip turned by `degrees` and a root raised by `rise`.
void expect_bar(const SkinnedMesh& mesh, const Vec3s& x, double degrees, double rise) {
  ASSERT_EQ(static_cast<int>(x.size()), mesh.vertex_count());
  const Vec3s bind = mesh.bind_positions();
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    const Vec3 expected = bent_bar(bind[v].x(), bind[v].y(), degrees) + Vec3(0, 0, rise);
    EXPECT_TRUE(is_near(x[v], expected, kAbs, kRel)) << "vertex " << v << " at bind (" << bind[v].transpose() << ")";
  }
}

TEST(CharacterBar, WeldsTheSharedColumnAndKeepsTheBind) {
  const SkinnedMesh mesh = SkinnedMesh::load(write_bar(), named("Bend"));
  // 2 x 6 source vertices, of which the two copies of the x = 1 column weld: 10 vertices, 8 triangles.
  EXPECT_EQ(mesh.vertex_count(), 10);
  EXPECT_EQ(mesh.triangles().size(), 8u);
  EXPECT_EQ(mesh.dropped_triangles(), 0);
  EXPECT_EQ(mesh.bone_count(), 2);
  EXPECT_EQ(mesh.animation_name(), "Bend");
  EXPECT_NEAR(mesh.duration(), 1.0, 1e-12);  // the last key time, 1 s, is exact in float
  ASSERT_EQ(mesh.instances().size(), 2u);
  const Vec3s bind = mesh.bind_positions();
  for (int s = 0; s < 12; ++s) {
    const int v = mesh.source_to_welded()[s];
    ASSERT_GE(v, 0);
    const double x = (s < 6 ? 0.0 : 1.0) + 0.5 * ((s % 6) / 2);
    EXPECT_TRUE(is_near(bind[v], Vec3(x, s % 2 == 0 ? -0.1 : 0.1, 0), kAbs, kRel)) << "source " << s;
  }
}

TEST(CharacterBar, TurnsTheTipWithSlerpAndHoldsTheEnds) {
  const SkinnedMesh mesh = SkinnedMesh::load(write_bar(), named("Bend"));
  Vec3s x;
  mesh.positions(0.0, x);
  expect_bar(mesh, x, 0.0, 0.0);
  mesh.positions(0.5, x);  // slerp halfway between 0 and 90 degrees
  expect_bar(mesh, x, 45.0, 0.0);
  mesh.positions(0.25, x);  // slerp keeps a constant angular speed
  expect_bar(mesh, x, 22.5, 0.0);
  mesh.positions(1.0, x);
  expect_bar(mesh, x, 90.0, 0.0);
  mesh.positions(3.0, x);  // after the end: held
  expect_bar(mesh, x, 90.0, 0.0);
  mesh.positions(-1.0, x);  // before the start: held
  expect_bar(mesh, x, 0.0, 0.0);
}

TEST(CharacterBar, OffsetAndSpeedMapSceneTimeToAnimationTime) {
  // animation time = 0.25 + 0.5 * scene time: scene time 0.5 plays the animation at 0.5 s, 45 degrees.
  const SkinnedMesh mesh = SkinnedMesh::load(write_bar(), named("Bend", 0.25, 0.5));
  Vec3s x;
  mesh.positions(0.5, x);
  expect_bar(mesh, x, 45.0, 0.0);
  mesh.positions(0.0, x);
  expect_bar(mesh, x, 22.5, 0.0);
}

TEST(CharacterBar, AnimationByIndexMovesTheRootAndEverythingOnIt) {
  AnimationChoice choice;
  choice.index = 1;
  const SkinnedMesh mesh = SkinnedMesh::load(write_bar(), choice);
  EXPECT_EQ(mesh.animation_name(), "Rise");
  EXPECT_NEAR(mesh.duration(), 2.0, 1e-12);
  Vec3s x;
  mesh.positions(0.5, x);  // lerp: a quarter of the 1 m rise
  expect_bar(mesh, x, 0.0, 0.25);
  mesh.positions(2.0, x);
  expect_bar(mesh, x, 0.0, 1.0);
}

TEST(CharacterBar, DropsAndCountsDegenerateAndRepeatedTriangles) {
  test::BarOptions options;
  options.extra_triangles = true;
  const SkinnedMesh mesh = SkinnedMesh::load(write_bar(options), named("Bend"));
  EXPECT_EQ(mesh.triangles().size(), 8u);
  EXPECT_EQ(mesh.dropped_triangles(), 2);
}

TEST(CharacterBar, EachPlacementOfAnUnskinnedMeshFollowsItsNode) {
  test::BarOptions options;
  options.plates = true;
  const SkinnedMesh mesh = SkinnedMesh::load(write_bar(options), named("Rise"));
  ASSERT_EQ(mesh.instances().size(), 4u);  // two bar primitives, the plate twice
  EXPECT_EQ(mesh.vertex_count(), 10 + 2 * 3);
  EXPECT_EQ(mesh.triangles().size(), 8u + 2u);
  Vec3s x;
  mesh.positions(2.0, x);  // the root, and plate_a with it, has risen by 1 m
  const Vec3s corners = test::plate();
  int checked = 0;
  for (const MeshInstance& instance : mesh.instances()) {
    if (instance.node != "plate_a" && instance.node != "plate_b") continue;
    const Vec3 shift = instance.node == "plate_a" ? Vec3(0, 0, 1) : Vec3(0, 5, 0);
    for (int v = 0; v < 3; ++v) {
      const int welded = mesh.source_to_welded()[instance.first_source + v];
      ASSERT_GE(welded, 0);
      EXPECT_TRUE(is_near(x[welded], corners[v] + shift, kAbs, kRel)) << instance.node << " corner " << v;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 6);
}

TEST(CharacterBar, WeightsAreDividedByTheirSum) {
  test::BarOptions options;
  options.half_weights = true;
  const SkinnedMesh mesh = SkinnedMesh::load(write_bar(options), named("Bend"));
  Vec3s x;
  mesh.positions(1.0, x);  // unnormalised, the x = 1.5 column would sit at half its bent position
  expect_bar(mesh, x, 90.0, 0.0);
}

TEST(CharacterBar, VerticesWithoutWeightsFollowTheMeshNode) {
  test::BarOptions options;
  options.unweighted_end = true;
  const SkinnedMesh mesh = SkinnedMesh::load(write_bar(options), named("Bend"));
  Vec3s x;
  mesh.positions(1.0, x);  // the tip has turned by 90 degrees, but the x = 2 column stays with node "bar"
  const Vec3s bind = mesh.bind_positions();
  int still = 0;
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    const bool is_end = bind[v].x() > 1.75;
    const Vec3 expected = is_end ? bind[v] : bent_bar(bind[v].x(), bind[v].y(), 90.0);
    EXPECT_TRUE(is_near(x[v], expected, kAbs, kRel)) << "vertex " << v;
    still += is_end;
  }
  EXPECT_EQ(still, 2);
}

}  // namespace
}  // namespace weft::character
