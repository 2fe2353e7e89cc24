#include "weft/obstacle/sdf_obstacle.hpp"

#include <algorithm>
#include <utility>

#include "weft/core/check.hpp"

namespace weft::obstacle {

SdfObstacle::SdfObstacle(std::string name, std::shared_ptr<const MeshSdf> sdf, RigidMotion motion)
    : name_(std::move(name)), sdf_(std::move(sdf)), motion_(std::move(motion)) {
  WEFT_CHECK(sdf_ != nullptr);
}

Sample SdfObstacle::sample(const Vec3& x, double t) const {
  const Pose pose = motion_.pose(t);
  // A rigid map preserves distances: phi_world(x) = phi_local(pose^-1 x), grad rotates with the pose.
  const SdfSample local = sdf_->sample(pose.apply_inverse(x));
  Sample s;
  s.phi = local.phi;
  s.normal = pose.rotation * local.gradient;
  // The obstacle's material point nearest x: x itself inside, its nearest surface point outside (for an open
  // mesh phi >= 0, so always the point on the sheet).
  const Vec3 nearest = x - std::max(local.phi, 0.0) * s.normal;
  s.velocity = motion_.velocity(nearest, t);
  return s;
}

}  // namespace weft::obstacle
