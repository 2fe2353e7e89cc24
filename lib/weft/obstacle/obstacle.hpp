#pragma once
// The obstacle interface every collision body implements: analytic shapes, and OpenVDB SDFs of rigid or
// deforming meshes. Queries are pure functions of (x, t) within what prepare() set up.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "weft/core/types.hpp"
#include "weft/obstacle/binding.hpp"

namespace weft::obstacle {

/// What the contact stage needs at one point and time.
struct Sample {
  double phi = 0.0;              ///< signed distance, m; negative inside
  Vec3 normal = Vec3::UnitY();   ///< unit outward normal, grad phi
  Vec3 velocity = Vec3::Zero();  ///< m/s, velocity of the obstacle's material point nearest x
};

/// Distance-field work of one obstacle, for run.json.
struct FieldStats {
  int builds = 0;              ///< fields built since the last take_field_stats()
  double build_seconds = 0.0;  ///< wall time of those builds, s
  std::int64_t voxels = 0;     ///< active voxels held now
  bool has_field = false;      ///< false for analytic shapes: nothing to report
};

class Obstacle {
 public:
  virtual ~Obstacle() = default;
  /// Signed distance, outward normal and surface velocity at world point x (m) and time t (s).
  virtual Sample sample(const Vec3& x, double t) const = 0;
  /// Name from the scene, for messages and statistics.
  virtual const std::string& name() const = 0;
  /// Called serially before a step from t0 to t1 (s): builds what that step's queries at points inside `reach`
  /// (world box, m) need, such as the distance fields of a deforming body. sample() may be called only for
  /// points in the reach of the latest prepare() and times in [t0, t1]. Rigid bodies need nothing.
  virtual void prepare(double /*t0*/, double /*t1*/, const Box3& /*reach*/) {}
  /// An upper bound of the speed (m/s) of the obstacle's surface points inside `reach` during [t0, t1]: the
  /// stepper limits dt so that the body moves at most the step displacement bound per step (no tunnelling).
  virtual double max_speed(const Box3& reach, double t0, double t1) const = 0;
  /// Binds world points x (m) to the body as it is at time t (s).
  virtual std::vector<Binding> bind(const Vec3s& x, double t) const = 0;
  /// World positions (m) at time t (s) of bound points; exactly x at the time of binding.
  virtual Vec3s bound_points(const std::vector<Binding>& bindings, double t) const = 0;
  /// Builds since the last call and what is held now; analytic shapes report nothing.
  virtual FieldStats take_field_stats() { return {}; }
};

using Obstacles = std::vector<std::unique_ptr<Obstacle>>;

}  // namespace weft::obstacle
