// Evaluation does not depend on the number of threads, and animated files give finite, moving surfaces.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cstring>
#include <filesystem>

#include "test_util.hpp"
#include "weft/character/skinned_mesh.hpp"

namespace weft::character {
namespace {

Vec3s positions_with_threads(const SkinnedMesh& mesh, double time, int threads) {
  const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  Vec3s x;
  mesh.positions(time, x);
  return x;
}

TEST(CharacterThreads, OneAndTwoThreadsGiveBitwiseEqualPositions) {
  const std::string path = test::assimp_model("X/BCN_Epileptic.X");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent (Debian package assimp-testmodels)";
  const SkinnedMesh mesh = SkinnedMesh::load(path, {});
  ASSERT_GT(mesh.vertex_count(), 2 * 512);     // more than one task's worth, so two threads do split the work
  const double time = 0.37 * mesh.duration();  // between keys: interpolation is exercised too
  const Vec3s one = positions_with_threads(mesh, time, 1);
  const Vec3s two = positions_with_threads(mesh, time, 2);
  ASSERT_EQ(one.size(), two.size());
  // Bitwise, not within a tolerance: each vertex is summed by one task in a fixed order.
  EXPECT_EQ(std::memcmp(one.data(), two.data(), one.size() * sizeof(Vec3)), 0);
}

TEST(CharacterAnimated, FbxSkeletonMovesTheSurfaceAndStaysFinite) {
  const std::string path = test::assimp_model("FBX/animation_with_skeleton.fbx");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent (Debian package assimp-testmodels)";
  const SkinnedMesh mesh = SkinnedMesh::load(path, {});
  EXPECT_GT(mesh.bone_count(), 0);
  EXPECT_GT(mesh.duration(), 0.0);
  const Vec3s bind = mesh.bind_positions();
  const double diagonal = test::diagonal(bind);
  Vec3s start, x;
  mesh.positions(0.0, start);
  for (const double f : {0.25, 0.5, 1.0}) {
    mesh.positions(f * mesh.duration(), x);
    double moved = 0.0;
    for (int v = 0; v < mesh.vertex_count(); ++v) {
      ASSERT_TRUE(x[v].allFinite()) << "vertex " << v << " at " << f << " of the animation";
      moved = std::max(moved, (x[v] - start[v]).norm());
    }
    EXPECT_GT(moved, 1e-2 * diagonal) << "at " << f << " of the animation";
  }
}

}  // namespace
}  // namespace weft::character
