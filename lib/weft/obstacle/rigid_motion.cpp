#include "weft/obstacle/rigid_motion.hpp"

#include <algorithm>
#include <cmath>

#include "weft/core/check.hpp"

namespace weft::obstacle {

RigidMotion::RigidMotion(const scene::Motion& motion, const Pose& base, const Vec3& pivot)
    : base_{base.rotation.normalized(), base.translation}, pivot_(pivot) {
  const std::size_t n = motion.keys.size();
  times_.reserve(n);
  translations_.reserve(n);
  rotations_.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const scene::MotionKey& key = motion.keys[k];
    WEFT_CHECK(std::isfinite(key.time));
    // The scene loader sorts keys and rejects duplicate times; a zero-length segment would have no velocity.
    if (k > 0) WEFT_CHECK_LT(times_.back(), key.time);
    Quat q = euler_degrees_to_quat(key.rotate).normalized();
    // q and -q are the same rotation; pick the one on the near side of the previous key so that the segment's
    // angle below is the shortest-path angle Eigen's slerp turns through.
    if (k > 0 && rotations_.back().dot(q) < 0.0) q.coeffs() = -q.coeffs();
    times_.push_back(key.time);
    translations_.push_back(key.translate);
    rotations_.push_back(q);
  }
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double dt = times_[k + 1] - times_[k];
    linear_.push_back((translations_[k + 1] - translations_[k]) / dt);
    // slerp(s, Q_k, Q_k+1) = (Q_k+1 Q_k^-1)^s Q_k: a constant turn about a world axis. With w = cos(angle / 2) >= 0
    // (signs aligned above) and |vec| = sin(angle / 2), the rotation vector is vec * angle / |vec|.
    const Quat delta = rotations_[k + 1] * rotations_[k].conjugate();
    const double sin_half = delta.vec().norm();
    const Vec3 rotation_vector =
        sin_half > 0.0 ? Vec3(delta.vec() * (2.0 * std::atan2(sin_half, delta.w()) / sin_half)) : Vec3::Zero();
    angular_.push_back(rotation_vector / dt);
  }
}

RigidMotion::Where RigidMotion::locate(double t) const {
  const int n = static_cast<int>(times_.size());
  // First key strictly after t; the segment that starts at or before t is the one before it.
  const int k = static_cast<int>(std::upper_bound(times_.begin(), times_.end(), t) - times_.begin()) - 1;
  if (k < 0) return {-1, 0.0};
  if (k >= n - 1) return {n - 1, 0.0};
  return {k, (t - times_[k]) / (times_[k + 1] - times_[k])};
}

Vec3 RigidMotion::translation_at(const Where& w) const {
  if (w.k < 0) return translations_.front();
  if (w.k + 1 >= static_cast<int>(times_.size())) return translations_[w.k];
  return translations_[w.k] + w.s * (translations_[w.k + 1] - translations_[w.k]);
}

Quat RigidMotion::rotation_at(const Where& w) const {
  if (w.k < 0) return rotations_.front();
  if (w.k + 1 >= static_cast<int>(times_.size())) return rotations_[w.k];
  return rotations_[w.k].slerp(w.s, rotations_[w.k + 1]).normalized();
}

Pose RigidMotion::offset(double t) const {
  if (is_static()) return Pose{};
  const Where w = locate(t);
  const Quat q = rotation_at(w);
  // x0 -> Q (x0 - p) + p + T
  return Pose{q, pivot_ + translation_at(w) - q * pivot_};
}

Pose RigidMotion::pose(double t) const {
  if (is_static()) return base_;
  const Where w = locate(t);
  const Quat q = rotation_at(w);
  // offset after base: x_local -> Q (R_b x_local + t_b - p) + p + T
  return Pose{(q * base_.rotation).normalized(), q * (base_.translation - pivot_) + pivot_ + translation_at(w)};
}

Vec3 RigidMotion::point(const Vec3& x0, double t) const {
  if (is_static()) return x0;
  const Where w = locate(t);
  return rotation_at(w) * (x0 - pivot_) + pivot_ + translation_at(w);
}

Vec3 RigidMotion::velocity(const Vec3& x, double t) const {
  if (is_static()) return Vec3::Zero();
  const Where w = locate(t);
  if (w.k < 0 || w.k + 1 >= static_cast<int>(times_.size())) return Vec3::Zero();
  // d/dt [Q (x0 - p) + p + T] = omega x Q (x0 - p) + T' = omega x (x - (p + T)) + T'
  return linear_[w.k] + angular_[w.k].cross(x - (pivot_ + translation_at(w)));
}

double RigidMotion::max_speed(const Box3& reach, double t0, double t1) const {
  double speed = 0.0;
  if (is_static() || reach.isEmpty()) return speed;
  const int segments = static_cast<int>(times_.size()) - 1;
  for (int k = 0; k < segments; ++k) {
    const double a = std::max(t0, times_[k]), b = std::min(t1, times_[k + 1]);
    if (a > b) continue;
    for (const double t : {a, b}) {
      const Vec3 centre = pivot_ + translation_at({k, (t - times_[k]) / (times_[k + 1] - times_[k])});
      for (int c = 0; c < 8; ++c) {
        const Vec3 corner = reach.corner(static_cast<Box3::CornerType>(c));
        speed = std::max(speed, (linear_[k] + angular_[k].cross(corner - centre)).norm());
      }
    }
  }
  return speed;
}

std::vector<Binding> RigidMotion::bind(const Vec3s& x, double t) const {
  const Pose p = pose(t);
  std::vector<Binding> out(x.size());
  for (size_t i = 0; i < x.size(); ++i) out[i].local = p.apply_inverse(x[i]);
  return out;
}

Vec3s RigidMotion::bound_points(const std::vector<Binding>& bindings, double t) const {
  const Pose p = pose(t);
  Vec3s out(bindings.size());
  for (size_t i = 0; i < bindings.size(); ++i) out[i] = p.apply(bindings[i].local);
  return out;
}

}  // namespace weft::obstacle
