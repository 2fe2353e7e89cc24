#include "weft/response/repulsions.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "weft/core/closest_point.hpp"
#include "weft/response/pair_impulse.hpp"

namespace weft::response {
namespace {

// A pair closer than the thickness.
struct Pair {
  PairFrame frame;
  double distance;
  bool is_vertex_face;
};

// A direction for a pair at (near) zero distance: the given one, else the fallback.
Vec3 unit_or(const Vec3& d, const Vec3& fallback) { return d.norm() > 1e-12 ? Vec3(d.normalized()) : fallback; }

// Closest points at an edge's endpoint are a vertex-face contact's business (Bridson et al. skip them here too).
bool is_interior(const SegmentPoints& s) { return s.s > 0.0 && s.s < 1.0 && s.u > 0.0 && s.u < 1.0; }

Vec3 segment_gap(const Vec3s& x, const proximity::Edge& a, const proximity::Edge& b, const SegmentPoints& s) {
  return x[a[0]] + s.s * (x[a[1]] - x[a[0]]) - (x[b[0]] + s.u * (x[b[1]] - x[b[0]]));
}

// The pairs closer than h at x, or that come within h by the end of the step at velocities v moving along their
// normal, sorted (the cache covers the step grown by h / 2).
std::vector<Pair> close_pairs(proximity::PairCache& cache, const Vec3s& x, const Vec3s& v, double dt, double h) {
  const Tris& triangles = cache.bvh().triangles();
  const std::vector<proximity::Edge>& edges = cache.bvh().edges();
  const auto face_point = [&](int p, int f) {
    const Tri& t = triangles[f];
    return closest_point_on_triangle(x[p], x[t[0]], x[t[1]], x[t[2]]);
  };
  const auto edge_points = [&](int i, int j) {
    return closest_points_on_segments(x[edges[i][0]], x[edges[i][1]], x[edges[j][0]], x[edges[j][1]]);
  };
  // The select's boxes hold the whole step; the boxes at x, a cheaper test than the closest points, drop most of
  // what they let through.
  const auto box = [&](std::initializer_list<int> vertices) {
    Box3 b;
    for (int i : vertices) b.extend(x[i]);
    return b;
  };
  // How far the four vertices may close in over the step: at most the largest relative speed of the first's against
  // the second's (a point of a primitive moves at a convex combination of its vertices' velocities).
  const auto closing = [&](std::initializer_list<int> first, std::initializer_list<int> second) {
    double fastest = 0.0;
    for (int a : first)
      for (int b : second) fastest = std::max(fastest, (v[a] - v[b]).squaredNorm());
    return dt * std::sqrt(fastest);
  };
  const auto apart = [&](const Box3& a, const Box3& b, double reach) {
    return a.squaredExteriorDistance(b) >= (h + reach) * (h + reach);
  };
  // Closer than h now, or by the end of the step moving along the normal of now.
  const auto near = [&](const Vec3& gap, const Vec3& rel) {
    const double d = gap.norm();
    return d < h || (d > 0.0 && d + dt * rel.dot(gap) / d < h);
  };
  const proximity::FeaturePairs found = cache.select(
      nullptr, {},
      [&](int p, int f) {
        const Tri& t = triangles[f];
        if (apart(box({p}), box({t[0], t[1], t[2]}), closing({p}, {t[0], t[1], t[2]}))) return false;
        const TrianglePoint c = face_point(p, f);
        const Vec3 w = c.barycentric;
        return near(x[p] - c.point, v[p] - (w[0] * v[t[0]] + w[1] * v[t[1]] + w[2] * v[t[2]]));
      },
      [&](int i, int j) {
        const proximity::Edge &a = edges[i], &b = edges[j];
        if (apart(box({a[0], a[1]}), box({b[0], b[1]}), closing({a[0], a[1]}, {b[0], b[1]}))) return false;
        const SegmentPoints s = edge_points(i, j);
        if (!is_interior(s)) return false;
        return near(segment_gap(x, a, b, s),
                    (1.0 - s.s) * v[a[0]] + s.s * v[a[1]] - (1.0 - s.u) * v[b[0]] - s.u * v[b[1]]);
      });
  // Each pair's frame at x, in parallel into its place: the list keeps the select's order.
  const size_t faces = found.vertex_face.size();
  const auto pair = [&](size_t k) -> Pair {
    if (k < faces) {
      const auto& [p, f] = found.vertex_face[k];
      const Tri& t = triangles[f];
      const TrianglePoint c = face_point(p, f);
      const Vec3 face = unit_or((x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]), Vec3::UnitY());
      const Vec3 n = unit_or(x[p] - c.point, (x[p] - c.point).dot(face) >= 0.0 ? face : Vec3(-face));
      return {{{p, t[0], t[1], t[2]}, {1.0, -c.barycentric[0], -c.barycentric[1], -c.barycentric[2]}, n},
              (x[p] - c.point).norm(),
              true};
    }
    const auto& [i, j] = found.edge_edge[k - faces];
    const proximity::Edge &a = edges[i], &b = edges[j];
    const SegmentPoints s = edge_points(i, j);
    const Vec3 gap = segment_gap(x, a, b, s);
    const Vec3 n = unit_or(gap, unit_or((x[a[1]] - x[a[0]]).cross(x[b[1]] - x[b[0]]), Vec3::UnitY()));
    return {{{a[0], a[1], b[0], b[1]}, {1.0 - s.s, s.s, -(1.0 - s.u), -s.u}, n}, gap.norm(), false};
  };
  std::vector<Pair> pairs(faces + found.edge_edge.size());
  tbb::parallel_for(tbb::blocked_range<size_t>(0, pairs.size(), 256), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t k = r.begin(); k < r.end(); ++k) pairs[k] = pair(k);
  });
  return pairs;
}

}  // namespace

RepulsionReport apply_repulsions(proximity::PairCache& cache, const Vec3s& x, const std::vector<double>& mass,
                                 const Vec3s& held, const RepulsionSettings& settings, double dt, Vec3s& v,
                                 std::vector<char>& changed) {
  RepulsionReport report;
  const double h = settings.thickness;
  if (!(h > 0.0)) return report;
  const std::vector<Pair> pairs = close_pairs(cache, x, v, dt, h);
  for (const Pair& p : pairs) {
    const PairMotion m = pair_motion(p.frame, mass, held, v);
    if (m.weight <= 0.0) continue;
    // Inelastic: end the approach, or for a pair still beyond h the part of it that would end the step inside h.
    // Spring: k d dt of impulse, at most what separates by 10% of the overlap d per step (Bridson et al. 2002, Sec.
    // 7.2). Friction acts on the inelastic part.
    const double stop = std::max(0.0, -(m.rel_n + std::max(0.0, p.distance - h) / dt));
    const double overlap = std::max(0.0, h - p.distance), after = m.rel_n + stop;
    const double spring = after < 0.1 * overlap / dt
                              ? std::min(dt * settings.stiffness * overlap * m.weight, 0.1 * overlap / dt - after)
                              : 0.0;
    apply_pair_change(p.frame, m, stop + spring, stop, settings.friction, v, changed);
    ++(p.is_vertex_face ? report.vertex_face : report.edge_edge);
  }
  return report;
}

}  // namespace weft::response
