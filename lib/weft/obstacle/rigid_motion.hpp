#pragma once
// Keyframed rigid motion of an obstacle: the placement at frame start, moved by offsets about a pivot.
#include <vector>

#include "weft/core/transform.hpp"
#include "weft/core/types.hpp"
#include "weft/obstacle/obstacle.hpp"
#include "weft/scene/scene.hpp"

namespace weft::obstacle {

/// A rigid motion given by keyframed offsets (T_k, Q_k) from the initial placement, about a world pivot p.
///
/// Semantics:
/// - Key k has time t_k (s, strictly increasing), translation T_k = `translate` (m) and rotation
///   Q_k = euler_degrees_to_quat(`rotate`).
/// - Between keys, T(t) is linear and Q(t) is Eigen's slerp (shortest path) of Q_k and Q_{k+1}, so each segment
///   turns at a constant world angular velocity omega_k = axis * angle(Q_{k+1} Q_k^-1) / (t_{k+1} - t_k).
/// - Before the first key the offset is the first key's; after the last key it is the last key's; the velocity
///   there is zero. At a key time the segment that starts there is used (for the velocity, zero at the last key).
/// - A material point at initial world position x0 is at x(t) = Q(t) (x0 - p) + p + T(t).
/// - With no keys the motion is static: identity offset, zero velocity.
class RigidMotion {
 public:
  /// Static motion at the identity placement, pivot at the origin.
  RigidMotion() = default;
  /// Motion `motion` (keys sorted by strictly increasing time) of a body placed by `base` (local -> world at the
  /// initial state), turning about the world point `pivot` (m).
  RigidMotion(const scene::Motion& motion, const Pose& base, const Vec3& pivot);

  /// True when there are no keys: the body never moves.
  bool is_static() const { return times_.empty(); }
  /// The initial placement, local shape coordinates -> world.
  const Pose& base() const { return base_; }
  /// World point the key rotations turn about, m.
  const Vec3& pivot() const { return pivot_; }

  /// The offset at time t (s) as a pose mapping initial world positions to current ones: x0 -> x(t).
  Pose offset(double t) const;
  /// The world pose at time t (s): local shape coordinates -> world, the offset composed with the base placement.
  Pose pose(double t) const;
  /// World position at time t (s) of the material point whose initial world position is x0 (m).
  Vec3 point(const Vec3& x0, double t) const;
  /// Velocity (m/s) of the material point at world position x (m) at time t (s): T'(t) + omega(t) x (x - (p + T(t))).
  Vec3 velocity(const Vec3& x, double t) const;
  /// The largest speed (m/s) of material points inside the world box `reach` at any time in [t0, t1]. Within a
  /// segment the velocity is affine in (x - c(t)) with c(t) linear, so |v| is convex there and its maximum is at a
  /// corner of the box at one end of the segment's part of [t0, t1].
  double max_speed(const Box3& reach, double t0, double t1) const;
  /// Binds world points x (m) at time t (s) to the body: their local coordinates.
  std::vector<Binding> bind(const Vec3s& x, double t) const;
  /// Where bound points are at time t (s), m.
  Vec3s bound_points(const std::vector<Binding>& bindings, double t) const;

 private:
  /// Where t falls: the segment index k (t_k <= t < t_{k+1}) and s = (t - t_k) / (t_{k+1} - t_k) in [0, 1);
  /// k = -1 before the first key, k = #keys - 1 at or after the last key (s = 0 in both cases).
  struct Where {
    int k = -1;
    double s = 0.0;
  };
  Where locate(double t) const;
  /// Translation and rotation offsets at `w`.
  Vec3 translation_at(const Where& w) const;
  Quat rotation_at(const Where& w) const;

  Pose base_;
  Vec3 pivot_ = Vec3::Zero();
  std::vector<double> times_;       ///< #K key times, s
  std::vector<Vec3> translations_;  ///< #K translation offsets T_k, m
  std::vector<Quat> rotations_;     ///< #K rotation offsets Q_k, signs chosen so consecutive keys have dot >= 0
  std::vector<Vec3> linear_;        ///< #K-1 segment translation velocities, m/s
  std::vector<Vec3> angular_;       ///< #K-1 segment world angular velocities, rad/s
};

}  // namespace weft::obstacle
