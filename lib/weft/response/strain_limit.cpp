#include "weft/response/strain_limit.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace weft::response {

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
                          const Vec3s& contact_normal, std::vector<char>& touched, Vec3s& v, Vec3s& push,
                          const std::vector<char>* moved) {
  const int n = static_cast<int>(x.size());
  touched.resize(n, 0);
  StrainReport report;
  // Aim slightly inside the limit so round-off in x + dt v cannot leave an edge just over it.
  const double hi = 1.0 + limit * (1.0 - 1e-6), lo = 1.0 - limit * (1.0 - 1e-6);
  const double hi_sq = (1.0 + limit) * (1.0 + limit), lo_sq = (1.0 - limit) * (1.0 - limit);
  // Corrects edge e; false when it is within the limit (or nothing can move).
  const auto correct = [&](int edge) {
    const model::Edge& e = s.edges[edge];
    const Vec3 d = (x[e.b] + dt * v[e.b]) - (x[e.a] + dt * v[e.a]);
    const double len_sq = d.squaredNorm(), rest_sq = e.rest_length * e.rest_length;
    if (len_sq <= hi_sq * rest_sq && len_sq >= lo_sq * rest_sq) return false;
    const double wa = s.is_pinned[e.a] ? 0.0 : 1.0 / s.mass[e.a];
    const double wb = s.is_pinned[e.b] ? 0.0 : 1.0 / s.mass[e.b];
    const double len = std::sqrt(len_sq);
    if (wa + wb == 0.0 || len == 0.0) return false;  // nothing can move, or no direction to move along
    const double target = std::clamp(len / e.rest_length, lo, hi) * e.rest_length;
    const double total = len - target;
    const Vec3 dir = d / len;
    const Vec3 dv = total / dt / (wa + wb) * dir;  // momentum change along the edge
    const Vec3 dv_a = outside(wa * dv, contact_normal, e.a), dv_b = outside(-wb * dv, contact_normal, e.b);
    v[e.a] += dv_a;
    v[e.b] += dv_b;
    if (!push.empty()) {
      // Kept as velocity: at most what ends the edge's own (non-push) stretching or compressing rate, like
      // contact's inelastic stop. The rest only corrects positions, as contact's push does: a violation that
      // contact holds in place (cloth caught on a body's corner) would otherwise become a velocity of
      // violation / dt, growing without bound as dt halves.
      const double rate = ((v[e.b] - dv_b - push[e.b]) - (v[e.a] - dv_a - push[e.a])).dot(dir) * dt;
      const double kept = total > 0.0 ? std::min(total, std::max(0.0, rate)) : std::max(total, std::min(0.0, rate));
      const double held = (total - kept) / total;
      push[e.a] += held * dv_a;
      push[e.b] += held * dv_b;
    }
    touched[e.a] = touched[e.b] = 1;
    return true;
  };
  // Gauss-Seidel over colours, in parallel within one (its edges share no vertex). An edge is looked at again only
  // when an end changed velocity since its colour's last turn: otherwise it stands as it was then, within the limit
  // (its own correction changes its ends). So after the first sweep only the edges at the few vertices still moving
  // are visited, with the same result as visiting all.
  const int colours = static_cast<int>(s.edge_colors.size());
  // With `moved`, the first sweep works like the later ones: the flagged vertices count as changes made before it.
  std::vector<int> changed;      // vertices changed, turn after turn (a vertex may repeat)
  std::vector<size_t> turn_end;  // per turn (sweep x colours + colour), the end of its changes in `changed`
  if (moved)
    for (int i = 0; i < n; ++i)
      if ((*moved)[i]) changed.push_back(i);
  std::vector<int> seen(s.edges.size(), -1), list;
  std::vector<char> fixed;
  for (; report.sweeps < max_sweeps; ++report.sweeps) {
    int corrected = 0;
    for (int c = 0; c < colours; ++c) {
      const int turn = report.sweeps * colours + c;
      const std::vector<int>* edges = &s.edge_colors[c];
      if (report.sweeps > 0 || moved) {
        list.clear();
        // The changes since this colour's last turn, that one included.
        const size_t from = turn - colours <= 0 ? 0 : turn_end[turn - colours - 1];
        for (size_t k = from; k < changed.size(); ++k) {
          const int vertex = changed[k];
          for (int i = s.edge_incidence.start[vertex]; i < s.edge_incidence.start[vertex + 1]; ++i) {
            const int e = s.edge_incidence.slot[i] / 2;
            if (s.edge_color[e] == c && seen[e] != turn) {
              seen[e] = turn;
              list.push_back(e);
            }
          }
        }
        edges = &list;
      }
      fixed.assign(edges->size(), 0);
      const auto sweep = [&](const tbb::blocked_range<size_t>& r) {
        for (size_t k = r.begin(); k != r.end(); ++k) fixed[k] = correct((*edges)[k]);
      };
      // A later sweep's few edges: a parallel loop would cost more to start than they take.
      constexpr size_t kGrain = 1024;
      if (edges->size() <= kGrain) {
        sweep(tbb::blocked_range<size_t>(0, edges->size()));
      } else {
        tbb::parallel_for(tbb::blocked_range<size_t>(0, edges->size(), kGrain), sweep);
      }
      for (size_t k = 0; k < edges->size(); ++k)
        if (fixed[k]) {
          ++corrected;
          changed.push_back(s.edges[(*edges)[k]].a);
          changed.push_back(s.edges[(*edges)[k]].b);
        }
      turn_end.push_back(changed.size());
    }
    report.corrected_edges += corrected;
    if (corrected == 0) {
      report.is_within = true;
      break;
    }
  }
  return report;
}

double max_edge_strain(const model::ClothSystem& s, const Vec3s& x) {
  double worst = 0.0;
  for (const model::Edge& e : s.edges)
    worst = std::max(worst, std::abs((x[e.b] - x[e.a]).norm() / e.rest_length - 1.0));
  return worst;
}

}  // namespace weft::response
