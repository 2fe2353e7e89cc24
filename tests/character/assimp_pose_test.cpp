// The skinned surface against poses built independently from assimp's own types, on the shipped test models.
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cfloat>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "test_util.hpp"
#include "weft/character/import_file.hpp"
#include "weft/character/skinned_mesh.hpp"

namespace weft::character {
namespace {

Vec3 to_vec3(const aiVector3D& v) { return Vec3(v.x, v.y, v.z); }

// A list's key at exactly `tick`, or its only key, which is held at every time; nullptr when it has neither.
template <class Key>
const Key* key_at(const Key* keys, unsigned count, double tick) {
  if (count == 1) return keys;
  for (unsigned k = 0; k < count; ++k) {
    if (keys[k].mTime == tick) return keys + k;
  }
  return nullptr;
}

// The pose of a file at one key time, from assimp's matrices alone: no interpolation, no weft code.
class AssimpPose {
 public:
  AssimpPose(const aiScene& scene, const aiAnimation& animation, double tick) : scene_(scene), tick_(tick) {
    for (unsigned c = 0; c < animation.mNumChannels; ++c) {
      channel_of_[scene.mRootNode->FindNode(animation.mChannels[c]->mNodeName)] = animation.mChannels[c];
    }
  }
  aiMatrix4x4 global(const aiNode* node) const {
    const auto found = channel_of_.find(node);
    aiMatrix4x4 local = node->mTransformation;
    if (found != channel_of_.end()) {
      const aiNodeAnim& c = *found->second;
      const aiVectorKey* s = key_at(c.mScalingKeys, c.mNumScalingKeys, tick_);
      const aiQuatKey* r = key_at(c.mRotationKeys, c.mNumRotationKeys, tick_);
      const aiVectorKey* p = key_at(c.mPositionKeys, c.mNumPositionKeys, tick_);
      EXPECT_TRUE(s && r && p) << "no key at tick " << tick_ << " for " << node->mName.C_Str();
      // Normalised as SkinnedMesh does: SimpleSkin stores its quaternions to 3 decimals, unit only to 2.3e-4.
      if (s && r && p) local = aiMatrix4x4(s->mValue, aiQuaternion(r->mValue).Normalize(), p->mValue);
    }
    return node->mParent ? global(node->mParent) * local : local;
  }
  // Linear blend skinning of mesh `m` placed at `node`, weights divided by their sum as SkinnedMesh does.
  std::vector<aiVector3D> skin(const aiMesh& mesh, const aiNode* node) const {
    std::vector<aiVector3D> sum(mesh.mNumVertices, aiVector3D(0, 0, 0));
    std::vector<float> weight(mesh.mNumVertices, 0.0f);
    for (unsigned b = 0; b < mesh.mNumBones; ++b) {
      const aiBone& bone = *mesh.mBones[b];
      const aiMatrix4x4 m = global(scene_.mRootNode->FindNode(bone.mName)) * bone.mOffsetMatrix;
      for (unsigned w = 0; w < bone.mNumWeights; ++w) {
        const aiVertexWeight& vw = bone.mWeights[w];
        sum[vw.mVertexId] += vw.mWeight * (m * mesh.mVertices[vw.mVertexId]);
        weight[vw.mVertexId] += vw.mWeight;
      }
    }
    const aiMatrix4x4 rigid = global(node);
    for (unsigned v = 0; v < mesh.mNumVertices; ++v)
      sum[v] = weight[v] > 0 ? sum[v] / weight[v] : rigid * mesh.mVertices[v];
    return sum;
  }

 private:
  const aiScene& scene_;
  double tick_;
  std::map<const aiNode*, const aiNodeAnim*> channel_of_;
};

// Ticks at which every key list with more than one key has a key.
std::vector<double> shared_key_ticks(const aiAnimation& animation) {
  std::set<double> shared;
  bool first = true;
  auto meet = [&](auto* keys, unsigned count) {
    if (count < 2) return;
    std::set<double> ticks;
    for (unsigned k = 0; k < count; ++k) ticks.insert(keys[k].mTime);
    if (!first) {
      std::set<double> both;
      std::set_intersection(shared.begin(), shared.end(), ticks.begin(), ticks.end(), std::inserter(both, both.end()));
      ticks = both;
    }
    shared = ticks;
    first = false;
  };
  for (unsigned c = 0; c < animation.mNumChannels; ++c) {
    const aiNodeAnim& channel = *animation.mChannels[c];
    meet(channel.mPositionKeys, channel.mNumPositionKeys);
    meet(channel.mRotationKeys, channel.mNumRotationKeys);
    meet(channel.mScalingKeys, channel.mNumScalingKeys);
  }
  return std::vector<double>(shared.begin(), shared.end());
}

// Nodes on the longest root-to-leaf path of `node`'s subtree.
int depth(const aiNode& node) {
  int deepest = 0;
  for (unsigned c = 0; c < node.mNumChildren; ++c) deepest = std::max(deepest, depth(*node.mChildren[c]));
  return deepest + 1;
}

// At up to 5 shared key times, the largest distance between SkinnedMesh and the assimp pose, over the diagonal.
// assimp computes in float, SkinnedMesh in double: each of the chained float matrix products along the hierarchy
// rounds at a few FLT_EPSILON of the model's size, so that is the scale of the allowed deviation, relative to the
// bounding-box diagonal (abs 0, as the model's size sets the scale): 4 * FLT_EPSILON per level of the hierarchy.
void expect_matches_assimp(const std::string& path) {
  const SkinnedMesh mesh = SkinnedMesh::load(path, {});
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, detail::import_flags());  // the same vertex order
  ASSERT_NE(scene, nullptr);
  const aiAnimation& animation = *scene->mAnimations[0];
  const double tps = animation.mTicksPerSecond > 0 ? animation.mTicksPerSecond : 25.0;
  const std::vector<double> ticks = shared_key_ticks(animation);
  EXPECT_GE(ticks.size(), 2u);
  const Vec3s bind = mesh.bind_positions();
  const double diagonal = test::diagonal(bind);
  double worst = 0.0, moved = 0.0;
  for (int pick = 0; pick < 5 && !ticks.empty(); ++pick) {
    const double tick = ticks[pick * (ticks.size() - 1) / 4];
    const AssimpPose pose(*scene, animation, tick);
    Vec3s x;
    mesh.positions(tick / tps, x);
    for (const MeshInstance& instance : mesh.instances()) {
      const aiMesh& part = *scene->mMeshes[instance.mesh];
      const std::vector<aiVector3D> expected = pose.skin(part, scene->mRootNode->FindNode(instance.node.c_str()));
      for (unsigned v = 0; v < part.mNumVertices; ++v) {
        const int welded = mesh.source_to_welded()[instance.first_source + v];
        if (welded < 0) continue;
        worst = std::max(worst, (x[welded] - to_vec3(expected[v])).norm() / diagonal);
        moved = std::max(moved, (x[welded] - bind[welded]).norm() / diagonal);
      }
    }
  }
  // The comparison means something only if the poses are far from the bind pose.
  EXPECT_GE(moved, 1e-2);
  const double allowed = 4 * FLT_EPSILON * depth(*scene->mRootNode);
  EXPECT_LE(worst, allowed);
  ::testing::Test::RecordProperty("worst_relative_deviation",
                                  (std::ostringstream() << worst << " allowed " << allowed).str());
}

TEST(CharacterAssimpPose, XCharacterMatchesAtKeyTimes) {
  const std::string path = test::assimp_model("X/BCN_Epileptic.X");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent (Debian package assimp-testmodels)";
  expect_matches_assimp(path);
}

TEST(CharacterAssimpPose, FbxCharacterMatchesAtKeyTimes) {
  const std::string path = test::assimp_model("FBX/animation_with_skeleton.fbx");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent (Debian package assimp-testmodels)";
  expect_matches_assimp(path);
}

TEST(CharacterAssimpPose, GltfSkinMatchesAtKeyTimes) {
  const std::string path = test::assimp_model("glTF2/simple_skin/simple_skin.gltf");  // Khronos' SimpleSkin
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent (Debian package assimp-testmodels)";
  expect_matches_assimp(path);
}

TEST(CharacterAssimpPose, ColladaRigidPartsMatchAtKeyTimes) {
  // 64 unskinned boxes in a chain of nodes 64 deep, each node turned by its own channel.
  const std::string path = test::assimp_model("Collada/anims_with_full_rotations_between_keys.DAE");
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " is absent (Debian package assimp-testmodels)";
  expect_matches_assimp(path);
}

}  // namespace
}  // namespace weft::character
