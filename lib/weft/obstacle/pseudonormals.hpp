#pragma once
// Angle-weighted pseudonormals of a closed triangle mesh (Baerentzen and Aanaes 2005, "Signed distance computation
// using the angle weighted pseudonormal"): the sign of (p - c) . n at the closest point c, with n the pseudonormal
// of the vertex, edge or face c lies on, is the sign of the distance. Lets a field of part of a closed mesh be
// signed without a flood fill, which a clipped (open) piece of the surface would defeat.
#include <optional>
#include <vector>

#include "weft/core/types.hpp"

namespace weft::obstacle {

struct Pseudonormals {
  std::vector<Vec3> face;                 ///< #F unit outward face normals
  std::vector<std::array<Vec3, 3>> edge;  ///< #F x 3: edge k runs from corner k to k+1; sum of its two faces' normals
  std::vector<Vec3> vertex;               ///< #V angle-weighted sums of incident face normals

  /// The pseudonormal at barycentric point `b` of triangle f: a vertex's when two weights are 0, an edge's when
  /// one is, else the face's (Ericson's closest point gives exact zeros on vertices and edges).
  Vec3 at(int f, const Tri& t, const Vec3& b) const;
};

/// Pseudonormals of a closed mesh whose triangles are consistently wound (every edge used twice, in opposite
/// directions), oriented outward (positive enclosed volume); nullopt when the winding is not consistent.
std::optional<Pseudonormals> pseudonormals_of(const Vec3s& vertices, const Tris& triangles);

}  // namespace weft::obstacle
