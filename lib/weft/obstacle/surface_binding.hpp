#pragma once
// Points bound to a deforming triangle mesh: the closest point of the nearest triangle, and the offset from it in
// the triangle's own frame, so that a point off the surface keeps its place as the triangle moves and turns.
#include <vector>

#include "weft/core/types.hpp"
#include "weft/obstacle/obstacle.hpp"

namespace weft::obstacle {

/// Binds each of x (m) to the mesh (triangles over positions, m): nearest triangle by exhaustive search (ties: the
/// lowest index), in parallel over the points; the result does not depend on the thread count.
std::vector<Binding> bind_to_mesh(const Tris& triangles, const Vec3s& positions, const Vec3s& x);

/// World position (m) of a point bound to the triangle whose corners are at p0, p1, p2.
Vec3 mesh_bound_point(const Binding& b, const Vec3& p0, const Vec3& p1, const Vec3& p2);

/// World positions (m) of bound points on the mesh at `positions`.
Vec3s mesh_bound_points(const Tris& triangles, const Vec3s& positions, const std::vector<Binding>& bindings);

}  // namespace weft::obstacle
