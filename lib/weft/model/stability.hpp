#pragma once
// The explicit elastic step's stability limit.
#include "weft/model/cloth_system.hpp"
#include "weft/model/forces.hpp"

namespace weft::model {

/// Largest angular frequency (rad/s) of the elastic forces at rest, sqrt(lambda_max(M^-1 K)), by power
/// iteration on M^-1/2 K M^-1/2 with K applied as a central difference of the forces. Pinned vertices
/// are held. The leapfrog step of Bridson et al. 2003 is stable for dt < 2 / omega_max.
double max_elastic_frequency(const ClothSystem& system, InternalForces& forces);

/// Bound on the decay rate (1/s) of the explicit bending damping, max_i sum_h d_h |u_i| sum_k |u_k| / m_i
/// (Gershgorin) at rest; explicit damping is stable for dt < 2 / rate.
double max_bending_damping_rate(const ClothSystem& system);

}  // namespace weft::model
