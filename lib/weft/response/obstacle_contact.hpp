#pragma once
// Cloth-obstacle contact: interface forecasting with a tolerance band (Bridson, Marino, Fedkiw 2003,
// Sec. 6) and Coulomb friction on the velocity relative to the obstacle (seed equation 3.12).
#include <vector>

#include "weft/model/cloth_system.hpp"
#include "weft/obstacle/obstacle.hpp"

namespace weft::response {

/// Per-obstacle contact constants; unset values come from the touching cloth.
struct ContactSettings {
  double friction = -1.0;  ///< Coulomb coefficient; < 0: the cloth's material friction
  double tau = -1.0;       ///< m, forecasting band; < 0: twice the cloth's thickness
  /// false: plain projection, points predicted closer than the thickness go to exactly the thickness (the
  /// baseline Bridson et al. 2003 improve on: it flattens folds onto the body)
  bool is_forecasting = true;
};

struct ContactReport {
  int contacts = 0;  ///< vertex-obstacle pairs whose velocity was changed in this pass
};

/// The monotone forecasting map (Bridson et al. 2003): phi in (-inf, tau] goes to [offset, tau],
/// m(phi) = offset + (tau - offset) exp((phi - tau) / (tau - offset)); m(tau) = tau with slope 1, so
/// points at different depths keep their order (folds survive) and all end at least `offset` outside.
double forecast_distance(double phi, double offset, double tau);

/// What one step's contact passes share.
struct ContactMemory {
  /// Target distances per vertex and obstacle (#V x #obstacles, m; NaN: no contact), fixed when a contact is
  /// first found in the step, so repeated passes (alternating with strain limiting) restore the target
  /// instead of pushing the cloth out further each time.
  std::vector<double> target;
  /// Per vertex, the part of the velocity change that only moves the point to its target (m/s). The step
  /// uses it for the position update and then removes it from the velocity, so a point resting in the band
  /// does not bounce out of it (a bounce would skip friction in the next step and let cloth creep).
  Vec3s push;
  /// Per vertex, the outward normal of its latest contact in this step (zero when none), so that strain
  /// limiting does not pull contact points back into the obstacle.
  Vec3s normal;
  /// Per vertex, whether it was still predicted inside an obstacle after its latest pass.
  std::vector<char> is_inside;
  /// Clears the memory for a step of `vertices` vertices and `obstacles` obstacles.
  void reset(int vertices, size_t obstacles);
};

/// Free vertices predicted inside an obstacle after the step's passes so far.
int unresolved_contacts(const ContactMemory& memory);

/// Sets memory.is_inside for every free vertex from its predicted position x + dt v at t1.
void mark_inside(const model::ClothSystem& system, const obstacle::Obstacles& obstacles, const Vec3s& x, double t1,
                 double dt, const Vec3s& v, ContactMemory& memory);

/// Changes velocities v (m/s) of the free vertices so that x + dt v ends outside every obstacle at time t1
/// by the cloth thickness. A point predicted below its target stops approaching the body (inelastic), then gets
/// the position-only push still missing to the target. Friction acts on the inelastic part, the part that ends
/// the approach. `memory` (reset at the start of a step) is shared by the step's passes. Vertices are
/// independent, so this runs in parallel. With `only` non-empty, just the vertices it flags are visited.
ContactReport respond_to_obstacles(const model::ClothSystem& system, const obstacle::Obstacles& obstacles,
                                   const std::vector<ContactSettings>& settings, const Vec3s& x, double t1, double dt,
                                   const std::vector<char>& only, ContactMemory& memory, Vec3s& v);

}  // namespace weft::response
