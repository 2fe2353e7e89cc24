#pragma once
// Exact intersection test of two closed triangles, on the exact predicates: the audit's narrow phase.
#include "weft/core/types.hpp"

namespace weft::collision {

/// True when closed triangles (a0, a1, a2) and (b0, b1, b2) share a point (touching counts). Exact for finite
/// coordinates: non-coplanar triangles meet iff an edge of one meets the other (their intersection is a segment
/// whose ends lie on edges); coplanar ones are tested in the plane, by exact 2D orientations. Degenerate triangles
/// (zero area) are handled as the segments or points they are.
bool triangles_intersect(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0, const Vec3& b1,
                         const Vec3& b2);

}  // namespace weft::collision
