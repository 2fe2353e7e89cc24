#pragma once
// Edge use counts of a triangle mesh: whether a surface is closed, so its distance field can be signed.
#include <cstdint>
#include <vector>

#include "weft/core/types.hpp"

namespace weft::scene {

struct EdgeUse {
  std::int64_t boundary = 0;      ///< edges used by exactly one triangle (holes, open garments)
  std::int64_t non_manifold = 0;  ///< edges used by more than two triangles
  bool is_closed() const { return boundary == 0 && non_manifold == 0; }
};

/// Counts edges by the number of triangles that use them (edges are unordered vertex index pairs).
EdgeUse count_edge_uses(const Tris& triangles);

}  // namespace weft::scene

namespace weft::scene {

/// A mesh's holes closed by fans: each boundary loop gets a new vertex (the mean of the loop's vertices, so it moves
/// with them) and one triangle per loop edge, wound to match the loop's triangles.
/// Loops that are not simple (a vertex on two boundary edges) stay open.
struct CappedHoles {
  Tris triangles;                       ///< the input triangles followed by the caps
  std::vector<std::vector<int>> loops;  ///< loop k's vertices; its cap vertex has index #V + k
};

/// Caps every simple boundary loop of `triangles` over `vertex_count` vertices.
CappedHoles cap_holes(const Tris& triangles, int vertex_count);

/// Appends the cap vertices of `loops` (the means of their vertices) to `x` (#V positions).
void append_cap_vertices(const std::vector<std::vector<int>>& loops, Vec3s& x);

}  // namespace weft::scene
