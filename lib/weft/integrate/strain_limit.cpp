#include "weft/integrate/strain_limit.hpp"

#include <algorithm>
#include <cmath>

namespace weft::integrate {

namespace {

// The velocity change dv of a vertex, less any part into its contact's obstacle.
Vec3 outside(const Vec3& dv, const Vec3s& contact_normal, int vertex) {
  if (contact_normal.empty()) return dv;
  const Vec3& n = contact_normal[vertex];
  const double into = dv.dot(n);
  return into < 0.0 ? Vec3(dv - into * n) : dv;
}

}  // namespace

StrainReport limit_strain(const model::ClothSystem& s, const Vec3s& x, double dt, double limit, int max_sweeps,
                          const Vec3s& contact_normal, Vec3s& v) {
  StrainReport report;
  // Aim slightly inside the limit so round-off in x + dt v cannot leave an edge just over it.
  const double hi = 1.0 + limit * (1.0 - 1e-6), lo = 1.0 - limit * (1.0 - 1e-6);
  const double hi_check = 1.0 + limit, lo_check = 1.0 - limit;
  for (; report.sweeps < max_sweeps; ++report.sweeps) {
    bool is_clean = true;
    for (const model::Edge& e : s.edges) {
      const double wa = s.is_pinned[e.a] ? 0.0 : 1.0 / s.mass[e.a];
      const double wb = s.is_pinned[e.b] ? 0.0 : 1.0 / s.mass[e.b];
      if (wa + wb == 0.0) continue;
      const Vec3 d = (x[e.b] + dt * v[e.b]) - (x[e.a] + dt * v[e.a]);
      const double len = d.norm();
      const double ratio = len / e.rest_length;
      if (ratio <= hi_check && ratio >= lo_check) continue;
      if (len == 0.0) continue;  // no direction to correct along; the other edges of the vertex will
      is_clean = false;
      ++report.corrected_edges;
      const double target = std::clamp(ratio, lo, hi) * e.rest_length;
      const Vec3 dv = (len - target) / dt / (wa + wb) * (d / len);  // momentum change along the edge
      v[e.a] += outside(wa * dv, contact_normal, e.a);
      v[e.b] += outside(-wb * dv, contact_normal, e.b);
    }
    if (is_clean) break;
  }
  return report;
}

double max_edge_strain(const model::ClothSystem& s, const Vec3s& x) {
  double worst = 0.0;
  for (const model::Edge& e : s.edges)
    worst = std::max(worst, std::abs((x[e.b] - x[e.a]).norm() / e.rest_length - 1.0));
  return worst;
}

}  // namespace weft::integrate
