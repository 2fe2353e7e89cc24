#pragma once
// A rigid body given by a mesh's distance field (MeshSdf, local coordinates) and moved by a RigidMotion.
#include <memory>
#include <string>

#include "weft/core/types.hpp"
#include "weft/obstacle/mesh_sdf.hpp"
#include "weft/obstacle/obstacle.hpp"
#include "weft/obstacle/rigid_motion.hpp"

namespace weft::obstacle {

/// A MeshSdf placed and moved rigidly: phi_world(x, t) = phi_local(pose(t)^-1 x), as for AnalyticObstacle.
///
/// For a closed mesh phi is signed (negative inside); for an open mesh it is the unsigned distance, >= 0, and the
/// caller subtracts a thickness. Beyond the band |phi| saturates at sdf().background() and the normal is the
/// field's +y fallback (local frame), so only samples with |phi| < background carry a meaningful normal.
class SdfObstacle final : public Obstacle {
 public:
  /// `sdf` (not null) in local coordinates, shared between obstacles that use the same mesh, mapped to world at
  /// time t by `motion.pose(t)`.
  SdfObstacle(std::string name, std::shared_ptr<const MeshSdf> sdf, RigidMotion motion);

  /// World phi (m) and unit normal at x (m) and t (s); velocity (m/s) of the material point nearest x: the surface
  /// point x - phi * normal when outside, x itself when inside (AnalyticObstacle's convention).
  Sample sample(const Vec3& x, double t) const override;
  /// Name from the scene.
  const std::string& name() const override { return name_; }
  /// The motion's largest speed inside `reach` during [t0, t1], m/s.
  double max_speed(const Box3& reach, double t0, double t1) const override { return motion_.max_speed(reach, t0, t1); }
  /// Local coordinates: the points move with the body.
  std::vector<Binding> bind(const Vec3s& x, double t) const override { return motion_.bind(x, t); }
  Vec3s bound_points(const std::vector<Binding>& b, double t) const override { return motion_.bound_points(b, t); }
  /// The build on the first call (the field is built once), and the voxels held.
  FieldStats take_field_stats() override;
  /// The field, local coordinates.
  const MeshSdf& sdf() const { return *sdf_; }
  /// The placement and keyframed motion.
  const RigidMotion& motion() const { return motion_; }

 private:
  std::string name_;
  std::shared_ptr<const MeshSdf> sdf_;
  RigidMotion motion_;
  bool is_build_reported_ = false;
};

}  // namespace weft::obstacle
