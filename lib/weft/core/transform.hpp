#pragma once
// Rigid placement helpers shared by the scene, obstacles and pins.
#include "weft/core/types.hpp"

namespace weft {

/// Rotation from Euler angles in degrees, applied about x, then y, then z (right-handed): R = Rz * Ry * Rx.
inline Quat euler_degrees_to_quat(const Vec3& deg) {
  const double k = 3.14159265358979323846 / 180.0;
  return Quat(Eigen::AngleAxisd(deg.z() * k, Vec3::UnitZ()) * Eigen::AngleAxisd(deg.y() * k, Vec3::UnitY()) *
              Eigen::AngleAxisd(deg.x() * k, Vec3::UnitX()));
}

/// A rigid pose: x_world = rotation * x + translation.
struct Pose {
  Quat rotation = Quat::Identity();
  Vec3 translation = Vec3::Zero();
  Vec3 apply(const Vec3& x) const { return rotation * x + translation; }
  Vec3 apply_inverse(const Vec3& x) const { return rotation.conjugate() * (x - translation); }
};

}  // namespace weft
