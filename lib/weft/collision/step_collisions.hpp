#pragma once
// Every vertex-face and edge-edge pair of a triangle mesh that may touch during a step: the broad phase (a
// hierarchy of boxes swept over the step, mesh_bvh.hpp) and the conservative narrow phase (ccd.hpp).
#include <vector>

#include "weft/collision/ccd.hpp"
#include "weft/core/types.hpp"
#include "weft/proximity/mesh_bvh.hpp"

namespace weft::collision {

/// Colliding pairs, each list sorted, and the candidates the broad phase passed to the narrow phase.
using StepCollisions = proximity::FeaturePairs;

/// The CCD settings of the step's collision detection: a query that needs more than 2000 boxes (a near-degenerate
/// configuration, grazing for a whole interval) is reported as a contact, which is conservative and leaves it to the
/// collision response; the time of impact gets 256 boxes (a lower bound a few percent below the exact one).
CcdSettings step_ccd_settings();

/// Whether vertex p may come within `min_distance` (m) of triangle t while every vertex moves linearly from x0 to
/// x1 (m). Conservative: never false when it does (ccd.hpp). A pair whose distance at the start exceeds what the
/// motion can close is answered without the CCD. On true, `*toi` (if not null) gets the CCD's lower bound on the
/// first time of contact, as a fraction of the step.
bool vertex_face_meets(const Vec3s& x0, const Vec3s& x1, int p, const Tri& t, double min_distance,
                       double* toi = nullptr);
/// The same for edges a and b.
bool edge_edge_meets(const Vec3s& x0, const Vec3s& x1, const proximity::Edge& a, const proximity::Edge& b,
                     double min_distance, double* toi = nullptr);

/// Colliding pairs and, per pair in the same order, the lower bound on its time of impact that found it.
struct TimedCollisions {
  StepCollisions pairs;
  std::vector<double> vertex_face_toi, edge_edge_toi;
};

/// Pairs of bvh's mesh, over positions x0 at the step's start and x1 at its end (m), that come within
/// `min_distance` (m) of each other during the step under linear motion; primitives that share a vertex are left
/// out. Conservative: no pair that touches is missed. Deterministic at any thread count. The tree is refit to the
/// step.
StepCollisions step_collisions(proximity::MeshBvh& bvh, const Vec3s& x0, const Vec3s& x1, double min_distance);

/// The same over a tree built for this one step (tests, `weft ccd`).
StepCollisions step_collisions(const Vec3s& x0, const Vec3s& x1, const Tris& triangles, double min_distance);

}  // namespace weft::collision
