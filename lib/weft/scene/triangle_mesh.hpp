#pragma once
// A triangle mesh in its own (local) coordinates, before the scene's transform places it.
#include <utility>
#include <vector>

#include "weft/core/types.hpp"

namespace weft::scene {

/// Vertex positions and triangles of one cloth before placement.
struct TriangleMesh {
  Vec3s positions;  ///< #V x 3, metres
  Tris triangles;   ///< #F x 3, vertex indices
  /// Texture coordinates as (vertex, uv) pairs, unique; a vertex on a UV seam has several. Empty: no UVs.
  std::vector<std::pair<int, Vec2>> uvs;
};

}  // namespace weft::scene
