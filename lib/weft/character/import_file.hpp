#pragma once
// Reading a file through assimp into weft's own types: the hierarchy, one animation, and unwelded vertices.
#include <string>
#include <vector>

#include "weft/character/skinned_mesh.hpp"

namespace weft::character::detail {

/// What SkinnedMesh::load reads from the file, before welding.
struct Imported {
  Rig rig;
  /// per source vertex, its influences sorted by (node, weight, point), weights summing to 1
  std::vector<std::vector<Influence>> influences;
  Tris triangles;  ///< source vertex indices
  std::vector<MeshInstance> instances;
  std::string animation_name;
  double ticks_per_second = 1.0;
  double duration_ticks = 0.0;
  int bone_count = 0;
  int ignored_primitives = 0;
};

/// The assimp post-processing steps (aiPostProcessSteps) the import uses, for tests that re-import a file the same
/// way and need its vertex order.
unsigned import_flags();

/// Imports `path` with the animation `choice` names; throws as SkinnedMesh::load does.
Imported import_file(const std::string& path, const AnimationChoice& choice);

}  // namespace weft::character::detail
