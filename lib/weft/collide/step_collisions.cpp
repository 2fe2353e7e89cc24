#include "weft/collide/step_collisions.hpp"

#include <algorithm>
#include <cmath>

#include "weft/collide/ccd.hpp"
#include "weft/core/closest_point.hpp"

namespace weft::collide {
namespace {

// Slack on the motion bound below: above the worst round-off of a closest-point distance (near-parallel edges,
// about sqrt(machine epsilon) x length = 1.5e-8 m for a 1 m edge), far below anything a cloth resolves.
constexpr double kBoundSlack = 1e-7;  // m

// Whether two primitives at distance d0 at the step's start can come within `min_distance`: under linear motion
// their gap changes by at most the largest relative displacement D of a vertex of one against a vertex of the
// other (each point of a primitive moves by a convex combination of its vertices' displacements), so d0 > D +
// min_distance proves the pair apart for the whole step. Most candidates of a cloth are neighbours moving together;
// this spares them the CCD.
bool may_meet(double d0, const std::array<Vec3, 4>& dx, int split, double min_distance) {
  double far = 0.0;
  for (int i = 0; i < split; ++i)
    for (int j = split; j < 4; ++j) far = std::max(far, (dx[i] - dx[j]).squaredNorm());
  return d0 <= std::sqrt(far) + min_distance + kBoundSlack;
}

// Whether the four points (a moving vertex and triangle, or two edges) can become coplanar during the step, which a
// touch at zero distance needs. Their triple product u . (v x w), with u, v, w differences of the points and linear
// in t, is a cubic whose Bernstein coefficients bound it on [0, 1] (Tang et al. 2014); when all four have one sign,
// beyond their round-off (each is a mean of triple products of rounded differences, off by a few epsilon times
// |u||v||w|; 1e-12 is ample), the points never become coplanar. Parallel layers of cloth sliding over each other
// are decided here instead of by the CCD's bisection.
bool may_be_coplanar(const std::array<Vec3, 4>& t0, const std::array<Vec3, 4>& t1, const std::array<int, 6>& ends) {
  const Vec3 u[2] = {t0[ends[0]] - t0[ends[1]], t1[ends[0]] - t1[ends[1]]};
  const Vec3 v[2] = {t0[ends[2]] - t0[ends[3]], t1[ends[2]] - t1[ends[3]]};
  const Vec3 w[2] = {t0[ends[4]] - t0[ends[5]], t1[ends[4]] - t1[ends[5]]};
  double c[4] = {0, 0, 0, 0}, scale = 0.0;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 2; ++k) {
        c[i + j + k] += u[i].dot(v[j].cross(w[k])) / (i + j + k == 0 || i + j + k == 3 ? 1.0 : 3.0);
        scale = std::max(scale, u[i].norm() * v[j].norm() * w[k].norm());
      }
  const double margin = 1e-12 * scale;
  const bool positive = c[0] > margin && c[1] > margin && c[2] > margin && c[3] > margin;
  const bool negative = c[0] < -margin && c[1] < -margin && c[2] < -margin && c[3] < -margin;
  return !(positive || negative);
}

}  // namespace

bool vertex_face_meets(const Vec3s& x0, const Vec3s& x1, int p, const Tri& t, double min_distance) {
  const double d0 = (x0[p] - closest_point_on_triangle(x0[p], x0[t[0]], x0[t[1]], x0[t[2]]).point).norm();
  if (!may_meet(d0, {x1[p] - x0[p], x1[t[0]] - x0[t[0]], x1[t[1]] - x0[t[1]], x1[t[2]] - x0[t[2]]}, 1, min_distance))
    return false;
  const std::array<Vec3, 4> a = {x0[p], x0[t[0]], x0[t[1]], x0[t[2]]}, b = {x1[p], x1[t[0]], x1[t[1]], x1[t[2]]};
  if (min_distance == 0.0 && !may_be_coplanar(a, b, {0, 1, 2, 1, 3, 1})) return false;
  return vertex_face_ccd(a, b, min_distance, nullptr);
}

bool edge_edge_meets(const Vec3s& x0, const Vec3s& x1, const Edge& a, const Edge& b, double min_distance) {
  const SegmentPoints c = closest_points_on_segments(x0[a[0]], x0[a[1]], x0[b[0]], x0[b[1]]);
  const double d0 = (x0[a[0]] + c.s * (x0[a[1]] - x0[a[0]]) - x0[b[0]] - c.u * (x0[b[1]] - x0[b[0]])).norm();
  if (!may_meet(d0, {x1[a[0]] - x0[a[0]], x1[a[1]] - x0[a[1]], x1[b[0]] - x0[b[0]], x1[b[1]] - x0[b[1]]}, 2,
                min_distance))
    return false;
  const std::array<Vec3, 4> s0 = {x0[a[0]], x0[a[1]], x0[b[0]], x0[b[1]]},
                            s1 = {x1[a[0]], x1[a[1]], x1[b[0]], x1[b[1]]};
  if (min_distance == 0.0 && !may_be_coplanar(s0, s1, {2, 0, 1, 0, 3, 2})) return false;
  return edge_edge_ccd(s0, s1, min_distance, nullptr);
}

StepCollisions step_collisions(MeshBvh& bvh, const Vec3s& x0, const Vec3s& x1, double min_distance) {
  // Half the distance on every vertex box: two primitives within min_distance have overlapping boxes.
  bvh.refit(x0, x1, 0.5 * min_distance);
  const Tris& triangles = bvh.triangles();
  const std::vector<Edge>& edges = bvh.edges();
  StepCollisions out =
      bvh.pairs([&](int p, int f) { return vertex_face_meets(x0, x1, p, triangles[f], min_distance); },
                [&](int i, int j) { return edge_edge_meets(x0, x1, edges[i], edges[j], min_distance); });
  std::sort(out.vertex_face.begin(), out.vertex_face.end());
  std::sort(out.edge_edge.begin(), out.edge_edge.end());
  return out;
}

StepCollisions step_collisions(const Vec3s& x0, const Vec3s& x1, const Tris& triangles, double min_distance) {
  MeshBvh bvh(triangles, x0);
  return step_collisions(bvh, x0, x1, min_distance);
}

}  // namespace weft::collide
