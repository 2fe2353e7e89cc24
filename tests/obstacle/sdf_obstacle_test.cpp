// SdfObstacle: a MeshSdf moved rigidly. Translation and rotation carry the field with the body; velocities are
// the rigid velocities of the nearest surface point.
#include "weft/obstacle/sdf_obstacle.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

#include "near.hpp"
#include "sphere_meshes.hpp"
#include "weft/core/check.hpp"

namespace weft::obstacle {
namespace {

using test::is_near;
using test::key;
using test::Tol;

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadius = 0.3;   // m
constexpr double kVoxel = 0.005;  // m
constexpr double kHalfWidth = 3.0;

// Poses and local points of O(1) m through a lerp, a slerp and a quaternion rotation: tens of roundings of
// eps = 2.2e-16, so local points move by ~1e-15 m. phi is 1-Lipschitz, so it moves as much; the normal is a
// difference of phi over a voxel (5e-3 m), so ~1e-15 / 5e-3 ~ 2e-13. 1e-12 (abs and rel) leaves 1000x on phi and
// 5x on normals; velocities of a few m/s get the same relative bound.
constexpr Tol kRoundOff{1e-12, 1e-12};

std::shared_ptr<const MeshSdf> sphere_sdf() {
  static const std::shared_ptr<const MeshSdf> sdf = [] {
    const test::Mesh m = test::icosphere(kRadius, 4);
    return std::make_shared<const MeshSdf>(m.vertices, m.triangles, kVoxel, kHalfWidth);
  }();
  return sdf;
}

std::vector<Vec3> points_near_the_sphere(const Vec3& centre, int count, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> gauss;
  std::uniform_real_distribution<double> s(-2.0 * kHalfWidth * kVoxel, 2.0 * kHalfWidth * kVoxel);
  std::vector<Vec3> out;
  for (int i = 0; i < count; ++i)
    out.push_back(centre + (kRadius + s(rng)) * Vec3(gauss(rng), gauss(rng), gauss(rng)).normalized());
  return out;
}

TEST(SdfObstacle, TranslatingBodyIsTheStaticFieldAtTheBackTranslatedPoint) {
  // Placed at c, moving by T = (0.2, 0.1, -0.3) m over 1 s.
  const Vec3 c(0.5, 1.0, -0.2), lift(0.2, 0.1, -0.3);
  scene::Motion motion;
  motion.keys = {key(0.0, Vec3::Zero(), Vec3::Zero()), key(1.0, lift, Vec3::Zero())};
  const SdfObstacle body("torso", sphere_sdf(), RigidMotion(motion, Pose{Quat::Identity(), c}, c));
  EXPECT_EQ(body.name(), "torso");
  const MeshSdf& sdf = *sphere_sdf();
  for (double t : {0.0, 0.25, 0.5, 1.0, 2.0}) {
    const Vec3 offset = c + std::clamp(t, 0.0, 1.0) * lift;
    // The segment's velocity, zero from the last key on (RigidMotion's convention).
    const Vec3 rigid = t < 1.0 ? lift : Vec3::Zero();
    for (const Vec3& x : points_near_the_sphere(offset, 500, 11)) {
      const Sample s = body.sample(x, t);
      ASSERT_TRUE(is_near(s.phi, sdf.phi(x - offset), kRoundOff)) << "t " << t << ", x " << x.transpose();
      ASSERT_TRUE(is_near(s.normal, sdf.gradient(x - offset), kRoundOff)) << "t " << t << ", x " << x.transpose();
      ASSERT_TRUE(is_near(s.velocity, rigid, kRoundOff)) << "t " << t << ", x " << x.transpose();
    }
  }
}

TEST(SdfObstacle, RotatingBodyCarriesItsFieldAndMovesItsSurface) {
  // A sphere centred on its pivot c, turning about z by 90 degrees in 1 s: omega = pi/2 rad/s.
  const Vec3 c(1.0, 0.0, 0.5);
  scene::Motion motion;
  motion.keys = {key(0.0, Vec3::Zero(), Vec3::Zero()), key(1.0, Vec3::Zero(), Vec3(0, 0, 90))};
  const RigidMotion rigid(motion, Pose{Quat::Identity(), c}, c);
  const SdfObstacle body("ball", sphere_sdf(), rigid);
  const Vec3 omega(0, 0, kPi / 2);
  const double t = 0.5;
  const Quat q = rigid.offset(t).rotation;
  // From mesh_sdf_test: near the surface normals are within facet angle + h / |x| (2.73 + 1.0 degrees) of radial,
  // and phi is within [s, s + delta + h^2 / (4 |x|)] of s = |x - c| - r (delta = 3.41e-4 m, the icosphere's depth
  // inside the sphere; 2.2e-5 m of interpolation).
  const double normal_angle = (2.73 + 1.0) * kPi / 180.0;
  const double phi_spread = 3.42e-4 + 2.2e-5;
  for (const Vec3& x0 : points_near_the_sphere(c, 500, 12)) {
    // A material point: its distance and (rotated) normal travel with it.
    const Vec3 x = rigid.point(x0, t);
    const Sample s0 = body.sample(x0, 0.0), s = body.sample(x, t);
    ASSERT_TRUE(is_near(s.phi, s0.phi, kRoundOff)) << "x0 " << x0.transpose();
    ASSERT_TRUE(is_near(s.normal, q * s0.normal, kRoundOff)) << "x0 " << x0.transpose();
    // Velocity: inside, the material point at x itself, omega x (x - c), to round-off.
    if (s.phi <= 0.0) {
      ASSERT_TRUE(is_near(s.velocity, omega.cross(x - c), kRoundOff)) << "x " << x.transpose();
      continue;
    }
    // Outside in the contact-relevant band, the nearest surface point x - phi n: with n = d + e (d radial,
    // |e| <= angle) it is c + r d + (s - phi) d - phi e, so the velocity error is at most |omega| (spread + phi
    // angle); 1e-9 m/s of float on top.
    if (s.phi > 1.5 * kVoxel) continue;
    const Vec3 surface = c + kRadius * (x - c).normalized();
    const double bound = omega.norm() * (phi_spread + s.phi * normal_angle) + 1e-9;
    ASSERT_TRUE(is_near(s.velocity, omega.cross(surface - c), Tol{bound, 0.0})) << "x " << x.transpose();
  }
}

TEST(SdfObstacle, OpenMeshGivesTheUnsignedDistance) {
  const test::Mesh m = test::square(0.1);
  const auto sdf = std::make_shared<const MeshSdf>(m.vertices, m.triangles, kVoxel, kHalfWidth);
  ASSERT_FALSE(sdf->is_closed());
  const SdfObstacle sheet("sheet", sdf, RigidMotion());
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-0.12, 0.12);
  for (int i = 0; i < 1000; ++i) ASSERT_GE(sheet.sample(Vec3(u(rng), u(rng), 0.1 * u(rng)), 0.0).phi, 0.0);
}

TEST(SdfObstacle, NullFieldIsABug) { EXPECT_THROW(SdfObstacle("x", nullptr, RigidMotion()), InternalError); }

}  // namespace
}  // namespace weft::obstacle
