// bind_positions() against assimp's own baking of the default node transforms (aiProcess_PreTransformVertices).
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include <assimp/Importer.hpp>
#include <cmath>
#include <filesystem>

#include "test_util.hpp"
#include "weft/character/skinned_mesh.hpp"

namespace weft::character {
namespace {

// Every vertex of every mesh of `path` imported with `flags`.
Vec3s assimp_vertices(const std::string& path, unsigned flags) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, flags);
  EXPECT_NE(scene, nullptr) << importer.GetErrorString();
  Vec3s out;
  for (unsigned m = 0; scene != nullptr && m < scene->mNumMeshes; ++m) {
    const aiMesh& mesh = *scene->mMeshes[m];
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      out.emplace_back(mesh.mVertices[v].x, mesh.mVertices[v].y, mesh.mVertices[v].z);
    }
  }
  return out;
}

// The distance from each point of `a` to the nearest of `b`, the largest over `a`.
double one_sided_distance(const Vec3s& a, const Vec3s& b) {
  double worst = 0.0;
  for (const Vec3& x : a) {
    double nearest = INFINITY;
    for (const Vec3& y : b) nearest = std::min(nearest, (x - y).squaredNorm());
    worst = std::max(worst, std::sqrt(nearest));
  }
  return worst;
}

constexpr unsigned kPlain = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices;

TEST(CharacterBindPose, RigidPartsMatchPreTransformedVertices) {
  // 64 unskinned boxes under nodes with rotations and translations of up to 120 m.
  const std::string path = test::assimp_model("Collada/anims_with_full_rotations_between_keys.DAE");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent (Debian package assimp-testmodels)";
  const Vec3s bind = SkinnedMesh::load(path, {}).bind_positions();
  const Vec3s baked = assimp_vertices(path, kPlain | aiProcess_PreTransformVertices);
  // assimp bakes in float: a few ulps of 120 m, 3e-5 m, on a 170 m diagonal. Allowed: 1e-6 of the diagonal (abs 0,
  // as the model's size sets the scale).
  const double tolerance = 1e-6 * test::diagonal(baked);
  EXPECT_LE(one_sided_distance(bind, baked), tolerance);
  EXPECT_LE(one_sided_distance(baked, bind), tolerance);
}

TEST(CharacterBindPose, SkinnedCharacterStaysInItsMeshSpace) {
  // BCN_Epileptic.X's mesh nodes turn their meshes by -90 degrees about x, which PreTransformVertices applies but
  // skinning does not: a skinned vertex is G_bone * offset * x (assimp's convention, and D3DX's for X files), so
  // in the default pose, where its offsets undo the bones' default transforms, the character stands in mesh space.
  // The animation agrees: its first frame is that pose (within 3e-6 m).
  const std::string path = test::assimp_model("X/BCN_Epileptic.X");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent (Debian package assimp-testmodels)";
  const SkinnedMesh mesh = SkinnedMesh::load(path, {});
  const Vec3s bind = mesh.bind_positions();
  const Vec3s raw = assimp_vertices(path, kPlain);
  // The offsets invert the default bone transforms to 2e-6 (float round-off in the exporter) on a 1.9 m model.
  // Allowed: 1e-5 of the bounding-box diagonal (abs 0, as the model's size sets the scale).
  const double diagonal = test::diagonal(raw);
  EXPECT_GT(diagonal, 1.0);  // metres: the 1.9 m character, not a unit mix-up
  EXPECT_LE(one_sided_distance(bind, raw), 1e-5 * diagonal);
  EXPECT_LE(one_sided_distance(raw, bind), 1e-5 * diagonal);
  Vec3s first;
  mesh.positions(0.0, first);
  for (int v = 0; v < mesh.vertex_count(); ++v) {
    ASSERT_LE((first[v] - bind[v]).norm(), 1e-5 * diagonal) << "vertex " << v;
  }
}

}  // namespace
}  // namespace weft::character
