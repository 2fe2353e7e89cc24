#pragma once
// The obstacle interface every collision body implements: analytic shapes now, OpenVDB SDFs of animated
// characters later. Queries are pure functions of (x, t) so the solver may evaluate them at any time.
#include <memory>
#include <string>
#include <vector>

#include "weft/core/types.hpp"

namespace weft::obstacle {

/// What the contact stage needs at one point and time.
struct Sample {
  double phi = 0.0;              ///< signed distance, m; negative inside
  Vec3 normal = Vec3::UnitY();   ///< unit outward normal, grad phi
  Vec3 velocity = Vec3::Zero();  ///< m/s, velocity of the obstacle's material point nearest x
};

class Obstacle {
 public:
  virtual ~Obstacle() = default;
  /// Signed distance, outward normal and surface velocity at world point x (m) and time t (s).
  virtual Sample sample(const Vec3& x, double t) const = 0;
  /// Name from the scene, for messages and statistics.
  virtual const std::string& name() const = 0;
};

using Obstacles = std::vector<std::unique_ptr<Obstacle>>;

}  // namespace weft::obstacle
