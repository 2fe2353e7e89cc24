#pragma once
// Inelastic impulses for the cloth-cloth collisions the repulsions left (Bridson, Fedkiw, Anderson 2002, Sec.
// 7.3): each colliding pair, at its time of impact, gets the normal impulse that leaves it a small separation at
// the end of the step, with Coulomb friction (seed equation 3.12). A few rounds of this settle most collisions
// one by one; what remains goes to the rigid impact zones (impact_zones.hpp).
#include <vector>

#include "weft/collision/step_collisions.hpp"
#include "weft/core/types.hpp"
#include "weft/proximity/mesh_bvh.hpp"

namespace weft::response {

struct ImpulseSettings {
  double separation = 0.0;  ///< m: the gap along the normal a pair is left with at the end of the step
  double friction = 0.0;    ///< Coulomb coefficient between the layers
};

/// Changes velocities v (m/s) of bvh's mesh at positions x (m) for each pair of `found` (a step of dt s) that
/// still collides when its turn comes, in the order given (`found` as detected at these x and v: a pair whose
/// vertices no earlier impulse moved takes its time of impact from there). `mass` and `held` as for apply_repulsions
/// (pinned vertices immovable; held ones may go out of their obstacle, not in). Each impulse is equal and opposite over
/// its pair (linear momentum kept). Vertices whose velocity changed are marked in `changed` (#V), and a vertex
/// without a `pressed` direction (#V, zero when none) gets the one its impulse pushed it along, so that strain
/// limiting can leave that direction alone. Returns the pairs that got an impulse.
int apply_collision_impulses(const proximity::MeshBvh& bvh, const collision::TimedCollisions& found, const Vec3s& x,
                             const std::vector<double>& mass, const Vec3s& held, const ImpulseSettings& settings,
                             double dt, Vec3s& v, std::vector<char>& changed, Vec3s& pressed);

}  // namespace weft::response
