#pragma once
// Conservative continuous collision detection of a vertex against a triangle and of an edge against an edge, both
// moving linearly over the step t in [0, 1] (seed equations 3.4, 3.5).
//
// Why not the coplanarity cubic. The 2002 paper (after Provot 1997) solves for the times when the four points are
// coplanar and tests the barycentric coordinates there. In floating point that misses contacts near degenerate
// configurations (coplanar motion, parallel edges, roots at t = 0 or 1, double roots; Wang et al. 2021 measured
// it), and a missed contact is a tunnelled cloth. weft instead uses the inclusion-based bisection of Wang,
// Ferguson, Schneider, Panozzo 2021 ("Tight Inclusion"), which cannot miss a contact. (Additive CCD, Li et al.
// 2020, is conservative too, but it stops only at a positive minimum distance and its answer depends on that gap;
// the inclusion test also decides the exact-touching queries of the benchmarks at d = 0.)
//
//   F(t, u, v) = p(t) - [f0(t) + u (f1(t) - f0(t)) + v (f2(t) - f0(t))]     vertex-face, u, v >= 0, u + v <= 1
//   F(t, u, v) = a0(t) + u (a1(t) - a0(t)) - [b0(t) + v (b1(t) - b0(t))]    edge-edge, u, v in [0, 1]
//
// with every point x(t) = x_t0 + (x_t1 - x_t0) t. The primitives are within distance d at some t iff F has a zero
// of |F| <= d in the domain. F is multilinear (degree <= 1 in each of t, u, v), so over a box of (t, u, v) each
// coordinate of F takes its extremes at the 8 corners: the hull of the corner values is the exact range, and
// widening it by the round-off bound below makes it a rigorous inclusion. A box whose inclusion misses the cube
// [-d, d]^3 holds no contact and is dropped (the cube contains the ball |F| <= d, so nothing is lost); the others
// are split in the variable that widens the inclusion most (vertex-face boxes with u_lo + v_lo > 1 hold no point
// of the triangle and are dropped too). A box whose inclusion lies within
// [-(d + tol), d + tol]^3 (tol = CcdSettings::tolerance, the codomain tolerance of Wang et al.) stands as a contact.
// The search runs twice over the same tree. To decide, depth first, earlier t first: that reaches a standing box in
// a few dozen splits even when the near-contact set is a whole curve or sheet (parallel edges sliding over each
// other), where a search in t order would refine the entire front. Then, for the time of impact, the boxes left
// are refined in order of their earliest t until the earliest one stands: every contact lies in a remaining box and
// none of them starts before it, so its earliest t is a lower bound on the time of impact (also when
// CcdSettings::max_toi_boxes runs out first: the bound is then looser). False alarms are limited to configurations
// that come within about tol + d (max norm) of touching, plus queries that exhaust CcdSettings::max_boxes
// (reported as contacts at the earliest remaining t, conservatively).
//
// Round-off bound (forward error analysis, unit round-off u = 2^-53, M = the largest |coordinate| of the eight
// input points along the axis). t, u and v at box corners are dyadic, hence exact. Each computed moving point
// x_t0 + (x_t1 - x_t0) t is off by <= 5 M u, a difference of two by <= 12 M u, its product with u or v by
// <= 14 M u, the face point f0 + e1 u + e2 v (magnitude <= 3 M over the square) by <= 37 M u, and F (magnitude
// <= 4 M) by <= 46 M u; the edge-edge F by <= 42 M u. weft widens by eps = 50 M u per axis (the margin covers
// second-order terms and the comparisons), plus 16 subnormal units for underflow. This is a per-query a-priori
// bound like Wang et al.'s filter, derived for the evaluation order in ccd.cpp (theirs is cubic in max(M, 1); this
// one is linear in M because t, u, v in [0, 1] never scale the magnitudes). No global state: thread-safe,
// deterministic.
#include <array>

#include "weft/core/types.hpp"

namespace weft::collision {

/// Settings of the inclusion bisection.
struct CcdSettings {
  /// codomain tolerance, m: a box whose inclusion of F lies within [-(d + tolerance), d + tolerance]^3 is reported
  /// as a contact; smaller gives fewer false alarms for more work (raised to 4x the round-off bound if below it)
  double tolerance = 1e-6;
  /// boxes examined before the query gives up and reports a contact at the earliest remaining time
  long max_boxes = 1'000'000;
  /// boxes spent sharpening the time of impact once a contact stands; when they run out the earliest remaining
  /// time is returned (still a lower bound, less tight)
  long max_toi_boxes = 10'000;
};

/// Vertex-face CCD. `t0`, `t1`: rows v, f0, f1, f2 at the start and end of the step, m. True when the vertex may
/// come within `min_distance` (m, >= 0) of the triangle for some t in [0, 1]; never false when it does. On true,
/// `*toi` (if not null) is a lower bound on the first such t.
bool vertex_face_ccd(const std::array<Vec3, 4>& t0, const std::array<Vec3, 4>& t1, double min_distance, double* toi,
                     const CcdSettings& settings = {});

/// Edge-edge CCD. `t0`, `t1`: rows a0, a1, b0, b1 (edge a, then edge b) at the start and end of the step, m.
/// Same contract as vertex_face_ccd.
bool edge_edge_ccd(const std::array<Vec3, 4>& t0, const std::array<Vec3, 4>& t1, double min_distance, double* toi,
                   const CcdSettings& settings = {});

}  // namespace weft::collision
