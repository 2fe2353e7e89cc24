#pragma once
// The end-of-frame proof that cloth does not pass through itself: every pair of triangles that share no vertex,
// tested exactly (triangle_intersection.hpp) after the BVH broad phase.
#include <utility>
#include <vector>

#include "weft/core/types.hpp"
#include "weft/proximity/bvh.hpp"

namespace weft::failsafe {

struct AuditReport {
  int intersecting_pairs = 0;              ///< triangle pairs that share a point but no vertex
  std::vector<std::pair<int, int>> pairs;  ///< those pairs (f < g), sorted
  long long candidate_pairs = 0;           ///< box-overlapping pairs sharing no vertex: those the exact test saw
};

/// Audits triangles (#F, of all cloths together, so cloth-cloth crossings count too). Pairs that share a vertex are
/// left out: they always touch, and a fold through a shared vertex is not a crossing of the surface's interior.
/// Deterministic at any thread count. The hierarchy is built once, at the positions given first, and refit at every
/// audit after that (its own, not the contact's: the audit checks the contact's result).
class IntersectionAudit {
 public:
  IntersectionAudit(const Vec3s& x, Tris triangles);
  /// The triangles at positions x (m).
  AuditReport run(const Vec3s& x);

 private:
  Tris triangles_;
  proximity::Bvh bvh_;
};

/// One audit at x over a hierarchy built for it.
AuditReport audit_self_intersections(const Vec3s& x, const Tris& triangles);

}  // namespace weft::failsafe
