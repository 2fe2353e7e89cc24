#pragma once
// Strain limiting (Bridson, Fedkiw, Anderson 2002, Sec. 6.2 as used by Bridson et al. 2003): velocity
// corrections along edges so that no edge ends the step stretched or compressed beyond the limit.
#include "weft/model/cloth_system.hpp"

namespace weft::response {

struct StrainReport {
  int sweeps = 0;
  int corrected_edges = 0;  ///< corrections made (an edge corrected in two sweeps counts twice)
  bool is_within = false;   ///< the last sweep corrected nothing: every edge ends within the limit
};

/// Modifies velocities v (m/s) so that every edge of x + dt v has |L / L0 - 1| <= limit, by mass-weighted
/// Gauss-Seidel sweeps in edge order (momentum-conserving; pinned vertices do not move). A vertex with a
/// nonzero `contact_normal` (#V, unit or zero; may be empty) keeps no correction into its obstacle: the
/// obstacle takes that reaction. Stops after `max_sweeps`; the report says what is left. Vertices whose
/// velocity changed are flagged in `touched` (#V; flags are only set, never cleared). The part of each correction
/// that undoes a violation the edge already had at x is added to `push` too (#V, or empty): the caller uses it
/// for the position update and then removes it from the velocity, as for the contact's push. With `moved` (#V),
/// every edge is known to have been within the limit at velocities that differ from v only at the flagged
/// vertices: the first sweep then looks only at their edges, with the same result as looking at all.
StrainReport limit_strain(const model::ClothSystem& system, const Vec3s& x, double dt, double limit, int max_sweeps,
                          const Vec3s& contact_normal, std::vector<char>& touched, Vec3s& v, Vec3s& push,
                          const std::vector<char>* moved = nullptr);

/// Largest |L / L0 - 1| over the edges at positions x.
double max_edge_strain(const model::ClothSystem& system, const Vec3s& x);

}  // namespace weft::response
