#include "weft/obstacle/sdf_obstacle.hpp"

#include <algorithm>
#include <utility>

#include "weft/core/check.hpp"
#include "weft/obstacle/rigid_sample.hpp"

namespace weft::obstacle {

SdfObstacle::SdfObstacle(std::string name, std::shared_ptr<const MeshSdf> sdf, RigidMotion motion)
    : name_(std::move(name)), sdf_(std::move(sdf)), motion_(std::move(motion)) {
  WEFT_CHECK(sdf_ != nullptr);
}

Sample SdfObstacle::sample(const Vec3& x, double t) const {
  return rigid_sample(motion_, x, t, [&](const Vec3& local) {
    const SdfSample d = sdf_->sample(local);
    return std::make_pair(d.phi, d.gradient);
  });
}

FieldStats SdfObstacle::take_field_stats() {
  FieldStats s;
  s.has_field = true;
  s.voxels = sdf_->active_voxels();
  if (!is_build_reported_) {
    s.builds = 1;
    s.build_seconds = sdf_->build_seconds();
    is_build_reported_ = true;
  }
  return s;
}

}  // namespace weft::obstacle
