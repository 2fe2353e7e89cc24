#pragma once
// Rigid impact zones, the failsafe of Bridson, Fedkiw, Anderson 2002 (Sec. 7.4, after Provot 1997): vertices of
// pairs that still collide are merged into zones that move rigidly through the step, with the linear and angular
// momentum of their vertices (seed equations 3.13-3.17; the corrected angular velocity omega = I^-1 L).
#include <vector>

#include "weft/core/types.hpp"
#include "weft/proximity/pair_cache.hpp"

namespace weft::failsafe {

/// The mass (kg) a caller gives a pinned vertex in a zone, so that the zone follows its motion; obstacle contact
/// (`held` below) does not move such a zone.
constexpr double kPinnedMass = 1e30;

/// Replaces the velocities of `zone`'s vertices (indices into x, v, mass) by the rigid motion with the same total
/// linear and angular momentum: v_i = v_cm + omega x (x_i - x_cm), omega = I^-1 L (seed equations 3.13-3.17).
/// Masses must be positive: a pinned vertex comes with kPinnedMass. A zone whose inertia is singular (collinear
/// vertices) takes the pseudo-inverse, which keeps the momentum the zone can carry. With `held` (#V outward obstacle
/// normals, zero when none; empty: no obstacle), a held vertex's normal velocity does not fall below the one it had:
/// the zone gets the normal impulses of its obstacle contacts, and momentum is kept in the directions they leave free.
void make_rigid(const std::vector<int>& zone, const Vec3s& x, const std::vector<double>& mass, Vec3s& v,
                const Vec3s& held = {});

struct ZoneReport {
  bool is_resolved = false;  ///< no pair collides any more
  int iterations = 0;        ///< rounds of detect, merge, make rigid
  int zones = 0;             ///< zones at the end
  int zone_vertices = 0;     ///< vertices in zones at the end
};

/// The failsafe loop over the cache's mesh: detect colliding pairs over the step (x, x + dt v), merge the vertices
/// of each pair and any zones they touch, make the zones that changed rigid, repeat until none collides or
/// `max_iterations` rounds have run (is_resolved false: the caller rejects the step and halves dt). With `changed`
/// (#V), the first round tests only pairs with a changed vertex: the caller found the others free of collisions.
/// `held` as for make_rigid.
ZoneReport resolve_with_impact_zones(proximity::PairCache& cache, const Vec3s& x, const std::vector<double>& mass,
                                     const Vec3s& held, double dt, double min_distance, int max_iterations, Vec3s& v,
                                     const std::vector<char>* changed = nullptr);

}  // namespace weft::failsafe
