#pragma once
// Proximity repulsions between cloth primitives closer than the thickness (Bridson, Fedkiw, Anderson 2002, Sec.
// 7.1-7.2): an inelastic impulse that stops the approach, a spring impulse proportional to the overlap but
// limited so the pair separates by at most 10% of the overlap per step, and Coulomb friction (seed equation 3.12),
// each spread over the vertices by the barycentric weights of the closest points.
//
// Pairs still farther apart than the thickness are forecast, as Bridson, Marino, Fedkiw 2003 forecast obstacle
// contact: one whose linear approach along its normal would end the step inside the thickness is slowed to end at
// it. Layers sliding onto each other then reach the collision pass already at contact distance, instead of as
// collisions that each cost a continuous test and an impulse round.
#include <vector>

#include "weft/core/types.hpp"
#include "weft/proximity/pair_cache.hpp"

namespace weft::response {

struct RepulsionSettings {
  double thickness = 0.0;  ///< m: pairs closer than this are repelled
  double stiffness = 0.0;  ///< N/m: the repulsion spring (Bridson et al. use the cloth's stretch stiffness)
  double friction = 0.0;   ///< Coulomb coefficient between the layers
};

struct RepulsionReport {
  int vertex_face = 0;  ///< vertex-triangle pairs repelled
  int edge_edge = 0;    ///< edge-edge pairs repelled
};

/// Changes velocities v (m/s) of the cache's mesh at positions x (m) for every vertex-triangle and edge-edge pair
/// that shares no vertex and is closer than settings.thickness, or would come within it by the end of the step dt
/// (s) at its present relative velocity along its normal: such a pair's inelastic impulse leaves it the approach
/// that ends at the thickness. The cache must cover the step x -> x + dt v grown by half the thickness
/// (PairCache::cover). `mass` (kg) of 0 marks a pinned vertex (not moved). A vertex with a nonzero `held` normal
/// (#V or empty; the outward normal of an obstacle it touches) takes impulses that push it out along that normal,
/// and is immovable for those that would push it in. Pairs are handled one after another in a fixed order
/// (deterministic); each impulse is equal and opposite over its pair, so linear momentum is kept. Vertices whose
/// velocity changed are marked in `changed` (#V).
RepulsionReport apply_repulsions(proximity::PairCache& cache, const Vec3s& x, const std::vector<double>& mass,
                                 const Vec3s& held, const RepulsionSettings& settings, double dt, Vec3s& v,
                                 std::vector<char>& changed);

}  // namespace weft::response
