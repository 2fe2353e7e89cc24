#pragma once
// Sampling a rigidly moving body from its field in local coordinates, shared by the analytic shapes and the
// mesh distance fields.
#include <algorithm>
#include <utility>

#include "weft/obstacle/obstacle.hpp"
#include "weft/obstacle/rigid_motion.hpp"

namespace weft::obstacle {

/// Sample at world point x and time t of a body moved by `motion`, whose signed distance (m) and unit
/// gradient at a local point are `local(x_local)`, returned as a pair.
template <class LocalField>
Sample rigid_sample(const RigidMotion& motion, const Vec3& x, double t, LocalField&& local) {
  const Pose pose = motion.pose(t);
  // A rigid map preserves distances: phi_world(x) = phi_local(pose^-1 x), grad rotates with the pose.
  const std::pair<double, Vec3> field = local(pose.apply_inverse(x));
  Sample s;
  s.phi = field.first;
  s.normal = pose.rotation * field.second;
  // The obstacle's material point nearest x: x itself inside, its nearest surface point outside (for an
  // unsigned field phi >= 0, so always the point on the sheet).
  const Vec3 nearest = x - std::max(s.phi, 0.0) * s.normal;
  s.velocity = motion.velocity(nearest, t);
  return s;
}

}  // namespace weft::obstacle
