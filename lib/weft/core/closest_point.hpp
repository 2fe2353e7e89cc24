#pragma once
// The point of a triangle closest to a query point, with its barycentric coordinates: velocities of a deforming
// surface are interpolated there (and sticky zones bind there).
#include "weft/core/types.hpp"

namespace weft {

struct TrianglePoint {
  Vec3 point = Vec3::Zero();        ///< m
  Vec3 barycentric = Vec3::Zero();  ///< weights of a, b, c; each >= 0, summing to 1
};

/// Closest point of triangle (a, b, c) to p, by the Voronoi regions of its vertices, edges and face (Ericson,
/// Real-Time Collision Detection, 2005, Sec. 5.1.5). A degenerate triangle gives its closest vertex or edge point.
TrianglePoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace weft

namespace weft {

struct SegmentPoints {
  double s = 0.0;  ///< on the first segment: p0 + s (p1 - p0), s in [0, 1]
  double u = 0.0;  ///< on the second: q0 + u (q1 - q0), u in [0, 1]
};

/// The closest points of segments (p0, p1) and (q0, q1) (Ericson 2005, Sec. 5.1.9); degenerate segments are points.
/// For parallel segments, one of the closest pairs.
SegmentPoints closest_points_on_segments(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1);

}  // namespace weft
