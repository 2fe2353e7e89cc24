#include "weft/integrate/strain_limit.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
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
                          const Vec3s& contact_normal, std::vector<char>& touched, Vec3s& v, Vec3s& push) {
  touched.resize(x.size(), 0);
  StrainReport report;
  // Aim slightly inside the limit so round-off in x + dt v cannot leave an edge just over it.
  const double hi = 1.0 + limit * (1.0 - 1e-6), lo = 1.0 - limit * (1.0 - 1e-6);
  const double hi_sq = (1.0 + limit) * (1.0 + limit), lo_sq = (1.0 - limit) * (1.0 - limit);
  for (; report.sweeps < max_sweeps; ++report.sweeps) {
    std::atomic<int> corrected{0};
    // Gauss-Seidel over colours, in parallel within one (its edges share no vertex).
    for (const std::vector<int>& colour : s.edge_colors) {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, colour.size(), 1024), [&](const tbb::blocked_range<size_t>& r) {
        int local = 0;
        for (size_t k = r.begin(); k != r.end(); ++k) {
          const model::Edge& e = s.edges[colour[k]];
          const Vec3 d = (x[e.b] + dt * v[e.b]) - (x[e.a] + dt * v[e.a]);
          const double len_sq = d.squaredNorm(), rest_sq = e.rest_length * e.rest_length;
          if (len_sq <= hi_sq * rest_sq && len_sq >= lo_sq * rest_sq) continue;
          const double wa = s.is_pinned[e.a] ? 0.0 : 1.0 / s.mass[e.a];
          const double wb = s.is_pinned[e.b] ? 0.0 : 1.0 / s.mass[e.b];
          const double len = std::sqrt(len_sq);
          if (wa + wb == 0.0 || len == 0.0) continue;  // nothing can move, or no direction to move along
          ++local;
          const double target = std::clamp(len / e.rest_length, lo, hi) * e.rest_length;
          const double total = len - target;
          const Vec3 dir = d / len;
          const Vec3 dv = total / dt / (wa + wb) * dir;  // momentum change along the edge
          const Vec3 dv_a = outside(wa * dv, contact_normal, e.a), dv_b = outside(-wb * dv, contact_normal, e.b);
          v[e.a] += dv_a;
          v[e.b] += dv_b;
          if (!push.empty()) {
            // Kept as velocity: at most what ends the edge's own (non-push) stretching or compressing rate, like
            // contact's inelastic stop. The rest only corrects positions, as contact's push does: a violation
            // that contact holds in place (cloth caught on a body's corner) would otherwise become a velocity of
            // violation / dt, growing without bound as dt halves.
            const double rate = ((v[e.b] - dv_b - push[e.b]) - (v[e.a] - dv_a - push[e.a])).dot(dir) * dt;
            const double kept =
                total > 0.0 ? std::min(total, std::max(0.0, rate)) : std::max(total, std::min(0.0, rate));
            const double held = (total - kept) / total;
            push[e.a] += held * dv_a;
            push[e.b] += held * dv_b;
          }
          touched[e.a] = touched[e.b] = 1;
        }
        corrected += local;
      });
    }
    report.corrected_edges += corrected.load();
    if (corrected.load() == 0) break;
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
