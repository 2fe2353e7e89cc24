#pragma once
// Skinned and node-animated meshes read through assimp, evaluated at any scene time.
#include <string>
#include <vector>

#include "weft/character/rig.hpp"
#include "weft/core/types.hpp"

namespace weft::character {

/// Which animation of the file drives the mesh, and how its clock maps to scene time.
struct AnimationChoice {
  std::string name;     ///< empty: use `index`
  int index = 0;        ///< used when `name` is empty
  double offset = 0.0;  ///< s: animation time = offset + speed * scene time
  double speed = 1.0;
};

/// One placement of one of the file's meshes: mesh `mesh` under node `node`. Its vertex v is source vertex
/// `first_source + v` (see SkinnedMesh::source_to_welded).
struct MeshInstance {
  int mesh = 0;
  std::string node;
  int first_source = 0;
};

/// A pull of vertex v towards node `node`: the vertex moves with weight * (node global * point).
struct Influence {
  int node = 0;         ///< index into Rig::nodes
  double weight = 1.0;  ///< weights of a vertex sum to 1
  Vec3 point;           ///< the vertex in the node's frame (bone offset matrix * bind vertex), m
};

/// All meshes of a file merged and welded into one triangle surface that follows the file's skeleton: a vertex
/// with bone weights moves as sum_b w_b * G_b * O_b * x_bind (G_b its bone node's global transform, O_b the bone's
/// offset matrix), one without as its mesh's node. Vertices are welded when their influences are exactly equal,
/// so that they move together at every time; each placement of a mesh by a node gets its own vertices.
class SkinnedMesh {
 public:
  /// Reads every mesh of the file (any format assimp reads: X, FBX, Collada, glTF...) with its bones and the
  /// chosen animation; the file's units are taken as metres. Throws IoError when the file cannot be read or
  /// imported, InputError for bad content (no animations, unknown animation, no triangles, non-finite or negative
  /// values, an index out of range). Messages give the reason only; the caller adds file and location.
  static SkinnedMesh load(const std::string& path, const AnimationChoice& choice);

  /// The surface's triangles, indices into the welded vertices.
  const Tris& triangles() const { return triangles_; }
  int vertex_count() const { return static_cast<int>(influence_begin_.size()) - 1; }
  /// positions  #V x 3, m, with every node at its default (non-animated) transform
  Vec3s bind_positions() const;
  /// positions  #V x 3, m, at `scene_time` (s): animation time offset + speed * scene_time, clamped to
  /// [0, duration()] (the ends are held; it does not loop). Thread-safe, and independent of the thread count.
  void positions(double scene_time, Vec3s& out) const;

  /// Length of the animation, s: animation time runs over [0, duration()].
  double duration() const { return duration_ticks_ / ticks_per_second_; }
  const std::string& animation_name() const { return animation_name_; }
  /// Nodes that skin some vertex (distinct bone nodes over all meshes).
  int bone_count() const { return bone_count_; }

  /// Triangles dropped after welding: a repeated vertex, or the same three vertices as an earlier triangle.
  int dropped_triangles() const { return dropped_triangles_; }
  /// Point and line primitives, which are not surface and are left out.
  int ignored_primitives() const { return ignored_primitives_; }
  /// The file's mesh placements, in depth-first node order.
  const std::vector<MeshInstance>& instances() const { return instances_; }
  /// Welded vertex of each source vertex (see MeshInstance), -1 for one that no kept triangle uses.
  const std::vector<int>& source_to_welded() const { return source_to_welded_; }
  /// The node hierarchy and the chosen animation's tracks.
  const Rig& rig() const { return rig_; }

 private:
  void skin(const std::vector<Transform>& globals, Vec3s& out) const;

  Rig rig_;
  // Influences of welded vertex v: influences_[influence_begin_[v] .. influence_begin_[v + 1]).
  std::vector<int> influence_begin_{0};
  std::vector<Influence> influences_;
  Tris triangles_;
  std::vector<int> source_to_welded_;
  std::vector<MeshInstance> instances_;
  std::string animation_name_;
  double ticks_per_second_ = 1.0;
  double duration_ticks_ = 0.0;
  double offset_ = 0.0;
  double speed_ = 1.0;
  int bone_count_ = 0;
  int dropped_triangles_ = 0;
  int ignored_primitives_ = 0;
};

}  // namespace weft::character
