#pragma once
// The explicit elastic step's stability limit.
#include "weft/model/cloth_system.hpp"
#include "weft/model/forces.hpp"

namespace weft::model {

/// Largest angular frequency (rad/s) of the elastic forces at rest, sqrt(lambda_max(M^-1 K)), by power
/// iteration on M^-1/2 K M^-1/2 with K applied as a central difference of the forces. Pinned vertices
/// are held. The leapfrog step of Bridson et al. 2003 is stable for dt < 2 / omega_max.
double max_elastic_frequency(const ClothSystem& system, InternalForces& forces);

}  // namespace weft::model
