#include "weft/failsafe/intersection_audit.hpp"

#include <tbb/combinable.h>

#include <functional>

#include "weft/collision/triangle_intersection.hpp"

namespace weft::failsafe {
namespace {

bool share_vertex(const Tri& a, const Tri& b) {
  for (int i : a)
    for (int j : b)
      if (i == j) return true;
  return false;
}

}  // namespace

IntersectionAudit::IntersectionAudit(const Vec3s& x, Tris triangles)
    : triangles_(std::move(triangles)), bvh_(x, triangles_) {}

AuditReport IntersectionAudit::run(const Vec3s& x) {
  // Touching counts as intersecting, so the boxes need no padding beyond exact contact; a zero pad keeps it exact.
  // Neighbours sharing a vertex always touch there and are not tested; the others go to the exact test during the
  // traversal, so only the hits are kept.
  bvh_.refit(x, 0.0);
  tbb::combinable<long long> candidates([] { return 0LL; });  // per thread: one shared counter would bounce
  AuditReport report;
  report.pairs = bvh_.overlapping_pairs([&](int f, int g) {
    const Tri& a = triangles_[f];
    const Tri& b = triangles_[g];
    if (share_vertex(a, b)) return false;
    ++candidates.local();
    return collision::triangles_intersect(x[a[0]], x[a[1]], x[a[2]], x[b[0]], x[b[1]], x[b[2]]);
  });
  report.candidate_pairs = candidates.combine(std::plus<>());
  report.intersecting_pairs = static_cast<int>(report.pairs.size());
  return report;
}

AuditReport audit_self_intersections(const Vec3s& x, const Tris& triangles) {
  return IntersectionAudit(x, triangles).run(x);
}

}  // namespace weft::failsafe
