#include "weft/collision/triangle_intersection.hpp"

#include <array>
#include <cmath>

#include "weft/collision/predicates.hpp"

namespace weft::collision {
namespace {

using Tri3 = std::array<Vec3, 3>;

// Closed 2D segments (p, q) and (r, s) in the coordinates (i, j) share a point.
bool segments_meet_2d(const Vec3& p, const Vec3& q, const Vec3& r, const Vec3& s, int i, int j) {
  const int o1 = orient2d(p, q, r, i, j), o2 = orient2d(p, q, s, i, j);
  const int o3 = orient2d(r, s, p, i, j), o4 = orient2d(r, s, q, i, j);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  // Collinear touching: a point of one on the other, within its bounding interval.
  const auto on = [&](const Vec3& a, const Vec3& b, const Vec3& x) {
    return std::min(a[i], b[i]) <= x[i] && x[i] <= std::max(a[i], b[i]) && std::min(a[j], b[j]) <= x[j] &&
           x[j] <= std::max(a[j], b[j]);
  };
  return (o1 == 0 && on(p, q, r)) || (o2 == 0 && on(p, q, s)) || (o3 == 0 && on(r, s, p)) || (o4 == 0 && on(r, s, q));
}

// Point x in the closed 2D triangle t (either winding, or degenerate: then only via the edge tests).
bool point_in_triangle_2d(const Vec3& x, const Tri3& t, int i, int j) {
  const int o0 = orient2d(t[0], t[1], x, i, j), o1 = orient2d(t[1], t[2], x, i, j), o2 = orient2d(t[2], t[0], x, i, j);
  const bool has_pos = o0 > 0 || o1 > 0 || o2 > 0, has_neg = o0 < 0 || o1 < 0 || o2 < 0;
  return !(has_pos && has_neg) && orient2d(t[0], t[1], t[2], i, j) != 0;
}

// The two coordinates kept when projecting out the axis along which the plane of (p, q, r) is most tilted. The
// normal is only used to pick an axis that does not flatten the triangle: any axis with a nonzero exact 2D area
// is a valid projection for a test that only uses signs.
void projection_axes(const Tri3& t, int& i, int& j) {
  const Vec3 n = (t[1] - t[0]).cross(t[2] - t[0]).cwiseAbs();
  const int drop = n.x() >= n.y() && n.x() >= n.z() ? 0 : (n.y() >= n.z() ? 1 : 2);
  i = (drop + 1) % 3;
  j = (drop + 2) % 3;
}

bool coplanar_meet(const Tri3& a, const Tri3& b, const Tri3& plane) {
  int i = 0, j = 1;
  projection_axes(plane, i, j);
  for (int k = 0; k < 3; ++k)
    for (int l = 0; l < 3; ++l)
      if (segments_meet_2d(a[k], a[(k + 1) % 3], b[l], b[(l + 1) % 3], i, j)) return true;
  return point_in_triangle_2d(a[0], b, i, j) || point_in_triangle_2d(b[0], a, i, j);
}

// Closed segment (s, e) meets closed triangle t (non-degenerate).
bool segment_meets_triangle(const Vec3& s, const Vec3& e, const Tri3& t) {
  const int os = orient3d(t[0], t[1], t[2], s), oe = orient3d(t[0], t[1], t[2], e);
  if (os * oe > 0) return false;
  if (os == 0 && oe == 0) {  // in the triangle's plane: a 2D question
    int i = 0, j = 1;
    projection_axes(t, i, j);
    for (int k = 0; k < 3; ++k)
      if (segments_meet_2d(s, e, t[k], t[(k + 1) % 3], i, j)) return true;
    return point_in_triangle_2d(s, t, i, j);
  }
  // The segment reaches the plane; its line passes through the closed triangle iff it is on one side of all three
  // edge planes through the line (zeros: on an edge or a vertex).
  const int o0 = orient3d(s, e, t[0], t[1]), o1 = orient3d(s, e, t[1], t[2]), o2 = orient3d(s, e, t[2], t[0]);
  const bool has_pos = o0 > 0 || o1 > 0 || o2 > 0, has_neg = o0 < 0 || o1 < 0 || o2 < 0;
  return !(has_pos && has_neg);
}

// Closed segments in space: coplanar and meeting in every coordinate projection (one of which is a bijection of
// their common plane, so meeting there is meeting in space).
bool segments_meet_3d(const Vec3& p, const Vec3& q, const Vec3& r, const Vec3& s) {
  if (orient3d(p, q, r, s) != 0) return false;
  for (int axis = 0; axis < 3; ++axis)
    if (!segments_meet_2d(p, q, r, s, axis, (axis + 1) % 3)) return false;
  return true;
}

bool is_degenerate(const Tri3& t) {
  // Exactly collinear: every 2D projection has zero area.
  return orient2d(t[0], t[1], t[2], 0, 1) == 0 && orient2d(t[0], t[1], t[2], 1, 2) == 0 &&
         orient2d(t[0], t[1], t[2], 2, 0) == 0;
}

}  // namespace

bool triangles_intersect(const Vec3& a0, const Vec3& a1, const Vec3& a2, const Vec3& b0, const Vec3& b1,
                         const Vec3& b2) {
  const Tri3 a{a0, a1, a2}, b{b0, b1, b2};
  const bool a_flat = is_degenerate(a), b_flat = is_degenerate(b);
  if (!a_flat && !b_flat) {
    const int s0 = orient3d(a0, a1, a2, b0), s1 = orient3d(a0, a1, a2, b1), s2 = orient3d(a0, a1, a2, b2);
    if ((s0 > 0 && s1 > 0 && s2 > 0) || (s0 < 0 && s1 < 0 && s2 < 0)) return false;
    if (s0 == 0 && s1 == 0 && s2 == 0) return coplanar_meet(a, b, a);
  }
  // Some edge of one meets the other (a degenerate triangle is its edges, tested against the other's area).
  for (int k = 0; k < 3; ++k) {
    if (!b_flat && segment_meets_triangle(a[k], a[(k + 1) % 3], b)) return true;
    if (!a_flat && segment_meets_triangle(b[k], b[(k + 1) % 3], a)) return true;
  }
  if (a_flat && b_flat)  // two segments (or points) in space
    for (int k = 0; k < 3; ++k)
      for (int l = 0; l < 3; ++l)
        if (segments_meet_3d(a[k], a[(k + 1) % 3], b[l], b[(l + 1) % 3])) return true;
  return false;
}

}  // namespace weft::collision
