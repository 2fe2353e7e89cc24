#pragma once
// Every vertex-face and edge-edge pair of a triangle mesh that may touch during a step: the broad phase (a BVH of
// boxes swept over the step, Bridson, Fedkiw, Anderson 2002, Sec. 5) and the conservative narrow phase (ccd.hpp).
#include <array>
#include <utility>
#include <vector>

#include "weft/core/types.hpp"

namespace weft::collide {

using Edge = std::array<int, 2>;

/// The unique edges of `triangles`, each as (min vertex, max vertex), sorted by (max vertex, min vertex): the order
/// the Scalable-CCD dataset numbers them in (../shared/validation/ccd/README.md), kept so its ids can be checked.
std::vector<Edge> unique_edges(const Tris& triangles);

struct StepCollisions {
  std::vector<std::pair<int, int>> vertex_face;  ///< (vertex, triangle) pairs that may touch, sorted
  std::vector<std::pair<int, int>> edge_edge;    ///< (edge, edge) index pairs, first < second, sorted
  long long vertex_face_candidates = 0;          ///< pairs the broad phase passed to the narrow phase
  long long edge_edge_candidates = 0;
};

/// Pairs of the mesh (`triangles`, `edges` over positions x0 at the step's start and x1 at its end, m) that come
/// within `min_distance` (m) of each other during the step under linear motion; primitives that share a vertex are
/// left out. Conservative: no pair that touches is missed (ccd.hpp). Deterministic at any thread count.
StepCollisions step_collisions(const Vec3s& x0, const Vec3s& x1, const Tris& triangles, const std::vector<Edge>& edges,
                               double min_distance);

}  // namespace weft::collide
