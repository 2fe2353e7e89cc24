#include "weft/collide/repulsions.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "weft/collide/bvh.hpp"
#include "weft/core/closest_point.hpp"

namespace weft::collide {
namespace {

// A close pair: four vertices with weights alpha (summing to 0, so the impulse is equal and opposite) and the
// unit normal from the second primitive to the first.
struct Pair {
  std::array<int, 4> vertex;
  std::array<double, 4> alpha;
  Vec3 normal;
  double distance;
  bool is_vertex_face;
};

Box3 grown(const Box3& b, double pad) {
  Box3 out = b;
  out.min().array() -= pad;
  out.max().array() += pad;
  return out;
}

// A direction for a pair at (near) zero distance: the given one, else the fallback.
Vec3 unit_or(const Vec3& d, const Vec3& fallback) { return d.norm() > 1e-12 ? Vec3(d.normalized()) : fallback; }

std::vector<Pair> close_pairs(const Vec3s& x, const Tris& triangles, const std::vector<Edge>& edges, double h) {
  std::vector<Pair> pairs;
  const Bvh faces(x, triangles, h);
  std::vector<int> near;
  for (int p = 0; p < static_cast<int>(x.size()); ++p) {
    near.clear();
    faces.query(Box3(x[p], x[p]), near);
    std::sort(near.begin(), near.end());
    for (int f : near) {
      const Tri& t = triangles[f];
      if (t[0] == p || t[1] == p || t[2] == p) continue;
      const TrianglePoint c = closest_point_on_triangle(x[p], x[t[0]], x[t[1]], x[t[2]]);
      const double d = (x[p] - c.point).norm();
      if (d >= h) continue;
      const Vec3 face = unit_or((x[t[1]] - x[t[0]]).cross(x[t[2]] - x[t[0]]), Vec3::UnitY());
      const Vec3 n = unit_or(x[p] - c.point, (x[p] - c.point).dot(face) >= 0.0 ? face : Vec3(-face));
      pairs.push_back(
          {{p, t[0], t[1], t[2]}, {1.0, -c.barycentric[0], -c.barycentric[1], -c.barycentric[2]}, n, d, true});
    }
  }
  std::vector<Box3> boxes(edges.size());
  for (size_t e = 0; e < edges.size(); ++e) {
    Box3 b;
    b.extend(x[edges[e][0]]);
    b.extend(x[edges[e][1]]);
    boxes[e] = grown(b, 0.5 * h);
  }
  for (const auto& [i, j] : Bvh(std::move(boxes)).overlapping_pairs()) {
    const Edge &a = edges[i], &b = edges[j];
    if (a[0] == b[0] || a[0] == b[1] || a[1] == b[0] || a[1] == b[1]) continue;
    const SegmentPoints s = closest_points_on_segments(x[a[0]], x[a[1]], x[b[0]], x[b[1]]);
    // Closest points at an endpoint are a vertex-face contact's business (Bridson et al. skip them here too).
    if (s.s <= 0.0 || s.s >= 1.0 || s.u <= 0.0 || s.u >= 1.0) continue;
    const Vec3 pa = x[a[0]] + s.s * (x[a[1]] - x[a[0]]), pb = x[b[0]] + s.u * (x[b[1]] - x[b[0]]);
    const double d = (pa - pb).norm();
    if (d >= h) continue;
    const Vec3 n = unit_or(pa - pb, unit_or((x[a[1]] - x[a[0]]).cross(x[b[1]] - x[b[0]]), Vec3::UnitY()));
    pairs.push_back({{a[0], a[1], b[0], b[1]}, {1.0 - s.s, s.s, -(1.0 - s.u), -s.u}, n, d, false});
  }
  return pairs;
}

}  // namespace

RepulsionReport apply_repulsions(const Vec3s& x, const Tris& triangles, const std::vector<Edge>& edges,
                                 const std::vector<double>& mass, const RepulsionSettings& settings, double dt,
                                 Vec3s& v) {
  RepulsionReport report;
  const double h = settings.thickness;
  if (!(h > 0.0)) return report;
  const std::vector<Pair> pairs = close_pairs(x, triangles, edges, h);
  for (const Pair& p : pairs) {
    Vec3 rel = Vec3::Zero();
    double weight = 0.0;  // sum alpha^2 / m: the pair's inverse effective mass
    std::array<double, 4> inv_mass{};
    for (int j = 0; j < 4; ++j) {
      inv_mass[j] = mass[p.vertex[j]] > 0.0 ? 1.0 / mass[p.vertex[j]] : 0.0;
      rel += p.alpha[j] * v[p.vertex[j]];
      weight += p.alpha[j] * p.alpha[j] * inv_mass[j];
    }
    if (weight <= 0.0) continue;
    const double rel_n = rel.dot(p.normal);
    // Inelastic: end the approach. Spring: k d dt of impulse, at most what separates by 10% of the overlap d per
    // step (Bridson et al. 2002, Sec. 7.2).
    const double stop = std::max(0.0, -rel_n);
    const double overlap = h - p.distance, after = rel_n + stop;
    const double spring = after < 0.1 * overlap / dt
                              ? std::min(dt * settings.stiffness * overlap * weight, 0.1 * overlap / dt - after)
                              : 0.0;
    // Seed equation 3.12 on the inelastic part, for the relative tangential velocity.
    const Vec3 rel_t = rel - rel_n * p.normal;
    const double t_norm = rel_t.norm();
    const double keep = t_norm > 0.0 ? std::max(1.0 - settings.friction * stop / t_norm, 0.0) : 1.0;
    const Vec3 change = (stop + spring) * p.normal - (1.0 - keep) * rel_t;  // of the relative velocity
    for (int j = 0; j < 4; ++j) v[p.vertex[j]] += (p.alpha[j] * inv_mass[j] / weight) * change;
    ++(p.is_vertex_face ? report.vertex_face : report.edge_edge);
  }
  return report;
}

}  // namespace weft::collide
