#include "weft/collide/intersection_audit.hpp"

#include <tbb/parallel_for.h>

#include "weft/collide/bvh.hpp"
#include "weft/collide/triangle_intersection.hpp"

namespace weft::collide {
namespace {

bool share_vertex(const Tri& a, const Tri& b) {
  for (int i : a)
    for (int j : b)
      if (i == j) return true;
  return false;
}

}  // namespace

AuditReport audit_self_intersections(const Vec3s& x, const Tris& triangles) {
  // Touching counts as intersecting, so the boxes need no padding beyond exact contact; a zero pad keeps it exact.
  const Bvh bvh(x, triangles, 0.0);
  const std::vector<std::pair<int, int>> candidates = bvh.overlapping_pairs();
  std::vector<char> hit(candidates.size(), 0);
  tbb::parallel_for(size_t(0), candidates.size(), [&](size_t k) {
    const Tri& a = triangles[candidates[k].first];
    const Tri& b = triangles[candidates[k].second];
    if (share_vertex(a, b)) return;
    hit[k] = triangles_intersect(x[a[0]], x[a[1]], x[a[2]], x[b[0]], x[b[1]], x[b[2]]);
  });
  AuditReport report;
  report.candidate_pairs = static_cast<long long>(candidates.size());
  for (size_t k = 0; k < candidates.size(); ++k)
    if (hit[k]) report.pairs.push_back(candidates[k]);
  report.intersecting_pairs = static_cast<int>(report.pairs.size());
  return report;
}

}  // namespace weft::collide
