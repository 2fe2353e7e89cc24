#include "weft/character/import_file.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <iterator>
#include <set>
#include <string>
#include <tuple>
#include <unordered_map>

#include "weft/character/read_keys.hpp"
#include "weft/core/error.hpp"
#include "weft/core/input_file.hpp"

namespace weft::character::detail {

namespace {

// assimp leaves mTicksPerSecond at 0 when the file does not say; its documentation and viewer then use 25.
constexpr double kDefaultTicksPerSecond = 25.0;

std::string quoted(const aiString& s) { return "'" + std::string(s.C_Str()) + "'"; }

const aiAnimation& choose_animation(const aiScene& scene, const AnimationChoice& choice) {
  const int count = static_cast<int>(scene.mNumAnimations);
  if (count == 0) throw InputError("the file has no animations (a static shape is a plain mesh)");
  std::string names;
  for (int a = 0; a < count; ++a) names += (a > 0 ? ", " : "") + quoted(scene.mAnimations[a]->mName);
  if (!choice.name.empty()) {
    for (int a = 0; a < count; ++a) {
      if (choice.name == scene.mAnimations[a]->mName.C_Str()) return *scene.mAnimations[a];
    }
    throw InputError("animation '" + choice.name + "' not found; the file has: " + names);
  }
  if (choice.index < 0 || choice.index >= count) {
    throw InputError("animation index " + std::to_string(choice.index) + " is out of range; the file has " +
                     std::to_string(count) + (count == 1 ? " animation: " : " animations: ") + names);
  }
  return *scene.mAnimations[choice.index];
}

// Depth-first, each node after its parent. The first node of a name wins, as in aiNode::FindNode.
void add_nodes(const aiNode& node, int parent, Rig& rig, std::vector<const aiNode*>& order,
               std::unordered_map<std::string, int>& index_of) {
  const int index = static_cast<int>(rig.nodes.size());
  Node added;
  added.parent = parent;
  added.rest = to_transform(node.mTransformation);
  if (!added.rest.matrix().allFinite()) throw InputError("node " + quoted(node.mName) + " has a non-finite transform");
  rig.nodes.push_back(added);
  order.push_back(&node);
  index_of.emplace(node.mName.C_Str(), index);
  for (unsigned c = 0; c < node.mNumChildren; ++c) add_nodes(*node.mChildren[c], index, rig, order, index_of);
}

// Influences of each vertex of `mesh`, placed by node `node_index`, sorted and with weights summing to 1.
std::vector<std::vector<Influence>> read_influences(const aiMesh& mesh, int node_index,
                                                    const std::unordered_map<std::string, int>& index_of,
                                                    std::set<int>& bones) {
  const std::string where = "mesh " + quoted(mesh.mName) + ": ";
  const unsigned n = mesh.mNumVertices;
  Vec3s bind(n);
  for (unsigned v = 0; v < n; ++v) {
    bind[v] = Vec3(mesh.mVertices[v].x, mesh.mVertices[v].y, mesh.mVertices[v].z);
    if (!bind[v].allFinite()) throw InputError(where + "vertex " + std::to_string(v) + " has a non-finite coordinate");
  }
  std::vector<std::vector<Influence>> influences(n);
  for (unsigned b = 0; b < mesh.mNumBones; ++b) {
    const aiBone& bone = *mesh.mBones[b];
    const std::string name = where + "bone " + quoted(bone.mName);
    const auto found = index_of.find(bone.mName.C_Str());
    if (found == index_of.end()) throw InputError(name + " names no node of the file");
    const Transform offset = to_transform(bone.mOffsetMatrix);
    if (!offset.matrix().allFinite()) throw InputError(name + " has a non-finite offset matrix");
    bones.insert(found->second);
    for (unsigned w = 0; w < bone.mNumWeights; ++w) {
      const aiVertexWeight& weight = bone.mWeights[w];
      const std::string which = name + " weight " + std::to_string(w);
      if (weight.mVertexId >= n) {
        throw InputError(which + " is for vertex " + std::to_string(weight.mVertexId) + ", but the mesh has " +
                         std::to_string(n) + " vertices");
      }
      if (!std::isfinite(weight.mWeight) || weight.mWeight < 0) {
        throw InputError(which + " is " + std::to_string(weight.mWeight) + " (expected a finite number >= 0)");
      }
      if (weight.mWeight > 0) {
        influences[weight.mVertexId].push_back({found->second, weight.mWeight, offset * bind[weight.mVertexId]});
      }
    }
  }
  for (unsigned v = 0; v < n; ++v) {
    std::vector<Influence>& list = influences[v];
    double sum = 0.0;
    for (const Influence& i : list) sum += i.weight;
    if (sum == 0.0) {
      // Unskinned meshes, and vertices without bone weights, follow the node that places the mesh.
      list = {Influence{node_index, 1.0, bind[v]}};
    } else {
      // Weights are divided by their sum: weights stored as floats that sum to 1 change by round-off only, and
      // a file whose weights do not (animation_with_skeleton.fbx) still blends its bones as an affine combination.
      for (Influence& i : list) i.weight /= sum;
    }
    std::sort(list.begin(), list.end(), [](const Influence& a, const Influence& b) {
      return std::tie(a.node, a.weight, a.point.x(), a.point.y(), a.point.z()) <
             std::tie(b.node, b.weight, b.point.x(), b.point.y(), b.point.z());
    });
  }
  return influences;
}

// Triangles of `mesh`, as source vertices first + v; points and lines are counted and left out.
void read_triangles(const aiMesh& mesh, int first, Imported& out) {
  const std::string where = "mesh " + quoted(mesh.mName) + ": face ";
  for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
    const aiFace& face = mesh.mFaces[f];
    if (face.mNumIndices < 3) {
      ++out.ignored_primitives;
      continue;
    }
    if (face.mNumIndices > 3) throw InputError(where + std::to_string(f) + " is not a triangle");
    Tri t;
    for (int k = 0; k < 3; ++k) {
      if (face.mIndices[k] >= mesh.mNumVertices) {
        throw InputError(where + std::to_string(f) + " refers to vertex " + std::to_string(face.mIndices[k]) +
                         ", but the mesh has " + std::to_string(mesh.mNumVertices) + " vertices");
      }
      t[k] = first + static_cast<int>(face.mIndices[k]);
    }
    out.triangles.push_back(t);
  }
}

}  // namespace

unsigned import_flags() {
  // No aiProcess_PreTransformVertices (it bakes the default pose and drops the bones), nor steps that rename or
  // remove bones or nodes; no aiProcess_LimitBoneWeights either, as the evaluation takes any number per vertex.
  return aiProcess_Triangulate | aiProcess_JoinIdenticalVertices;
}

Imported import_file(const std::string& path, const AnimationChoice& choice) {
  if (!std::isfinite(choice.offset) || !std::isfinite(choice.speed)) {
    throw InputError("animation offset and speed must be finite");
  }
  check_readable(path, "skinned mesh");
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(path, import_flags());
  if (scene == nullptr || scene->mRootNode == nullptr) throw IoError(importer.GetErrorString());
  const aiAnimation& animation = choose_animation(*scene, choice);

  Imported out;
  out.animation_name = animation.mName.C_Str();
  out.ticks_per_second = animation.mTicksPerSecond > 0 ? animation.mTicksPerSecond : kDefaultTicksPerSecond;
  out.duration_ticks = animation.mDuration;
  if (!std::isfinite(out.ticks_per_second) || !std::isfinite(out.duration_ticks) || out.duration_ticks < 0) {
    throw InputError("animation " + quoted(animation.mName) + " has a duration of " +
                     std::to_string(out.duration_ticks) + " ticks at " + std::to_string(out.ticks_per_second) +
                     " ticks per second");
  }

  std::vector<const aiNode*> order;
  std::unordered_map<std::string, int> index_of;
  add_nodes(*scene->mRootNode, -1, out.rig, order, index_of);
  for (unsigned c = 0; c < animation.mNumChannels; ++c) {
    const aiNodeAnim& channel = *animation.mChannels[c];
    const auto found = index_of.find(channel.mNodeName.C_Str());
    if (found == index_of.end()) {
      throw InputError("the animation moves node " + quoted(channel.mNodeName) + ", which is not in the file");
    }
    Node& node = out.rig.nodes[found->second];
    if (node.track >= 0) throw InputError("the animation moves node " + quoted(channel.mNodeName) + " twice");
    node.track = static_cast<int>(out.rig.tracks.size());
    out.rig.tracks.push_back(read_track(channel, order[found->second]->mTransformation));
  }

  std::set<int> bones;
  int first = 0;
  for (std::size_t i = 0; i < order.size(); ++i) {
    for (unsigned k = 0; k < order[i]->mNumMeshes; ++k) {
      const unsigned m = order[i]->mMeshes[k];
      if (m >= scene->mNumMeshes) {
        throw InputError("node " + quoted(order[i]->mName) + " places mesh " + std::to_string(m) +
                         ", but the file has " + std::to_string(scene->mNumMeshes) + " meshes");
      }
      out.instances.push_back({static_cast<int>(m), order[i]->mName.C_Str(), first});
      std::vector<std::vector<Influence>> influences =
          read_influences(*scene->mMeshes[m], static_cast<int>(i), index_of, bones);
      std::move(influences.begin(), influences.end(), std::back_inserter(out.influences));
      read_triangles(*scene->mMeshes[m], first, out);
      first += static_cast<int>(scene->mMeshes[m]->mNumVertices);
    }
  }
  out.bone_count = static_cast<int>(bones.size());
  return out;
}

}  // namespace weft::character::detail
