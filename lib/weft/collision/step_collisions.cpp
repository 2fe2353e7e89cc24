#include "weft/collision/step_collisions.hpp"

#include <algorithm>
#include <cmath>

#include "weft/collision/ccd.hpp"
#include "weft/core/closest_point.hpp"

namespace weft::collision {
namespace {

// Slack on the motion bound below: above the worst round-off of a closest-point distance (near-parallel edges,
// about sqrt(machine epsilon) x length = 1.5e-8 m for a 1 m edge), far below anything a cloth resolves.
constexpr double kBoundSlack = 1e-7;  // m

// The distance between the pair's primitives at time t of the step, given their four points at its start (a) and
// end (b): vertex 0 against triangle 1-3, or edge 0-1 against edge 2-3.
double gap_at(const std::array<Vec3, 4>& a, const std::array<Vec3, 4>& b, double t, bool is_vertex_face) {
  std::array<Vec3, 4> p;
  for (int k = 0; k < 4; ++k) p[k] = a[k] + t * (b[k] - a[k]);
  if (is_vertex_face) return (p[0] - closest_point_on_triangle(p[0], p[1], p[2], p[3]).point).norm();
  const SegmentPoints c = closest_points_on_segments(p[0], p[1], p[2], p[3]);
  return (p[0] + c.s * (p[1] - p[0]) - p[2] - c.u * (p[3] - p[2])).norm();
}

// Under linear motion the pair's distance d(t) changes no faster than the largest relative displacement D of a
// vertex of one primitive against a vertex of the other (each point of a primitive moves by a convex combination of
// its vertices' displacements). So on [lo, hi], d(t) >= (d(lo) + d(hi) - (hi - lo) D) / 2, and when that exceeds
// `reach` the pair stays apart there; otherwise the interval is halved, a few times. Most candidates of a cloth
// (neighbours moving together, layers resting on each other) are proved apart this way, without the CCD.
bool stays_apart(const std::array<Vec3, 4>& a, const std::array<Vec3, 4>& b, bool is_vertex_face, double lo,
                 double d_lo, double hi, double d_hi, double D, double reach, int depth) {
  if (0.5 * (d_lo + d_hi - (hi - lo) * D) > reach) return true;
  if (depth == 0) return false;
  const double mid = 0.5 * (lo + hi), d_mid = gap_at(a, b, mid, is_vertex_face);
  return d_mid > reach && stays_apart(a, b, is_vertex_face, lo, d_lo, mid, d_mid, D, reach, depth - 1) &&
         stays_apart(a, b, is_vertex_face, mid, d_mid, hi, d_hi, D, reach, depth - 1);
}

// Halvings of the step in stays_apart: at most 2^4 - 1 more distances, against a CCD that costs ~100 of them.
constexpr int kApartDepth = 4;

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

namespace {

// Whether the pair (four points at the step's start a and end b) may come within min_distance: the distance bound,
// the coplanarity test (at zero distance), then the CCD.
bool pair_meets(const std::array<Vec3, 4>& a, const std::array<Vec3, 4>& b, bool is_vertex_face, double min_distance,
                double* toi) {
  const int split = is_vertex_face ? 1 : 2;
  double far = 0.0;
  for (int i = 0; i < split; ++i)
    for (int j = split; j < 4; ++j) far = std::max(far, ((b[i] - a[i]) - (b[j] - a[j])).squaredNorm());
  const double D = std::sqrt(far), reach = min_distance + kBoundSlack;
  // The start's boxes of the two primitives are apart by at most their distance: a cheaper first look.
  Box3 first, second;
  for (int k = 0; k < 4; ++k) (k < split ? first : second).extend(a[k]);
  if (first.squaredExteriorDistance(second) > (D + reach) * (D + reach)) return false;
  const double d0 = gap_at(a, b, 0.0, is_vertex_face);
  if (d0 > D + reach) return false;  // d(t) >= d0 - t D
  if (min_distance == 0.0 &&
      !may_be_coplanar(a, b,
                       is_vertex_face ? std::array<int, 6>{0, 1, 2, 1, 3, 1} : std::array<int, 6>{2, 0, 1, 0, 3, 2}))
    return false;
  if (d0 > reach &&
      stays_apart(a, b, is_vertex_face, 0.0, d0, 1.0, gap_at(a, b, 1.0, is_vertex_face), D, reach, kApartDepth))
    return false;
  const CcdSettings settings = step_ccd_settings();
  return is_vertex_face ? vertex_face_ccd(a, b, min_distance, toi, settings)
                        : edge_edge_ccd(a, b, min_distance, toi, settings);
}

}  // namespace

CcdSettings step_ccd_settings() {
  CcdSettings s;
  s.max_boxes = 2000;
  s.max_toi_boxes = 256;
  return s;
}

bool vertex_face_meets(const Vec3s& x0, const Vec3s& x1, int p, const Tri& t, double min_distance, double* toi) {
  return pair_meets({x0[p], x0[t[0]], x0[t[1]], x0[t[2]]}, {x1[p], x1[t[0]], x1[t[1]], x1[t[2]]}, true, min_distance,
                    toi);
}

bool edge_edge_meets(const Vec3s& x0, const Vec3s& x1, const proximity::Edge& a, const proximity::Edge& b,
                     double min_distance, double* toi) {
  return pair_meets({x0[a[0]], x0[a[1]], x0[b[0]], x0[b[1]]}, {x1[a[0]], x1[a[1]], x1[b[0]], x1[b[1]]}, false,
                    min_distance, toi);
}

StepCollisions step_collisions(proximity::MeshBvh& bvh, const Vec3s& x0, const Vec3s& x1, double min_distance) {
  // Half the distance on every vertex box: two primitives within min_distance have overlapping boxes.
  bvh.refit(x0, x1, 0.5 * min_distance);
  const Tris& triangles = bvh.triangles();
  const std::vector<proximity::Edge>& edges = bvh.edges();
  StepCollisions out =
      bvh.pairs([&](int p, int f) { return vertex_face_meets(x0, x1, p, triangles[f], min_distance); },
                [&](int i, int j) { return edge_edge_meets(x0, x1, edges[i], edges[j], min_distance); });
  std::sort(out.vertex_face.begin(), out.vertex_face.end());
  std::sort(out.edge_edge.begin(), out.edge_edge.end());
  return out;
}

StepCollisions step_collisions(const Vec3s& x0, const Vec3s& x1, const Tris& triangles, double min_distance) {
  proximity::MeshBvh bvh(triangles, x0);
  return step_collisions(bvh, x0, x1, min_distance);
}

}  // namespace weft::collision
