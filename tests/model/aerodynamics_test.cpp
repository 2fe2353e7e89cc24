// Air forces: the flat-plate closed forms, the lift's direction, the Jacobian bound the step relies on, no energy
// gain in still air, the wind as a function of time, and the same bits at any thread count.
#include "weft/model/aerodynamics.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <Eigen/SVD>
#include <cmath>
#include <random>

#include "../support/grid_cloth.hpp"

namespace weft::model {
namespace {

// Air with only the chosen coefficients, rho = 1.2 kg/m^3.
scene::Air air_with(double drag, double lift, double friction) {
  scene::Air a;
  a.density = 1.2;
  a.drag = drag;
  a.lift = lift;
  a.friction = friction;
  return a;
}

// A right triangle of area 0.5 m^2 in the XZ plane, wound so that its normal is +y.
const Vec3 kX0(0, 0, 0), kX1(0, 0, 1), kX2(1, 0, 0);
constexpr double kArea = 0.5;

// Round-off of a few products of O(1) numbers: 1e-12 abs on forces of O(1) N, 1e-12 rel.
constexpr double kAbs = 1e-12, kRel = 1e-12;

TEST(TriangleAirForce, PlateFacingTheFlowGetsHalfRhoCdAVSquared) {
  ASSERT_NEAR((kX1 - kX0).cross(kX2 - kX0).normalized().y(), 1.0, 1e-15);
  const scene::Air air = air_with(1.17, 0.5, 0.01);  // lift and friction must vanish face-on
  for (const double speed : {0.3, 2.0, 30.0}) {
    // Moving along -y through still air, i.e. wind along +y on a still plate: drag pushes along +y.
    const TriangleAirForce a = triangle_air_force(air, kX0, kX1, kX2, Vec3(0, -speed, 0));
    const double expected = 0.5 * 1.2 * 1.17 * kArea * speed * speed;
    EXPECT_NEAR(a.force.y(), expected, kAbs + kRel * expected) << speed;
    EXPECT_NEAR(a.force.x(), 0.0, kAbs) << speed;
    EXPECT_NEAR(a.force.z(), 0.0, kAbs) << speed;
    // Either side of the plate: the same magnitude, against the motion.
    const TriangleAirForce b = triangle_air_force(air, kX0, kX1, kX2, Vec3(0, speed, 0));
    EXPECT_NEAR(b.force.y(), -expected, kAbs + kRel * expected) << speed;
  }
}

TEST(TriangleAirForce, EdgeOnPlateGetsNoNormalDragOnlySkinFriction) {
  const scene::Air air = air_with(1.0, 0.5, 0.01);
  const Vec3 u(3.0, 0.0, 4.0);  // in the plate's plane, |u| = 5 m/s
  const TriangleAirForce a = triangle_air_force(air, kX0, kX1, kX2, u);
  EXPECT_NEAR(a.force.y(), 0.0, kAbs);  // no pressure drag, no lift
  // Skin friction only: -rho A C_f |u| u / 2.
  const Vec3 expected = -0.5 * 1.2 * 0.01 * kArea * u.norm() * u;
  EXPECT_NEAR((a.force - expected).norm(), 0.0, kAbs + kRel * expected.norm());
  // Nearly edge-on (1 degree): the normal force is a small fraction of the face-on drag.
  const double tilt = M_PI / 180.0;
  const Vec3 grazing = 5.0 * Vec3(std::cos(tilt), -std::sin(tilt), 0.0);
  const TriangleAirForce g = triangle_air_force(air_with(1.0, 0.0, 0.0), kX0, kX1, kX2, grazing);
  const double face_on = 0.5 * 1.2 * 1.0 * kArea * 25.0;
  EXPECT_NEAR(g.force.y(), face_on * std::sin(tilt) * std::sin(tilt), kAbs + kRel * face_on);
}

TEST(TriangleAirForce, LiftIsAcrossTheVelocityInThePlaneOfNormalAndVelocity) {
  const scene::Air lift_only = air_with(0.0, 0.8, 0.0);
  const Vec3 n(0, 1, 0);
  for (const double degrees : {10.0, 30.0, 45.0, 70.0}) {
    const double a = degrees * M_PI / 180.0;
    // Plate moving along +x and down into the air at attack angle a, i.e. the wind comes from below-front.
    const Vec3 u = 4.0 * Vec3(std::cos(a), -std::sin(a), 0.0);
    const Vec3 f = triangle_air_force(lift_only, kX0, kX1, kX2, u).force;
    const double expected = 0.5 * 1.2 * 0.8 * kArea * u.squaredNorm() * std::sin(a) * std::cos(a);
    EXPECT_NEAR(f.norm(), expected, kAbs + kRel * expected) << degrees;
    EXPECT_NEAR(f.dot(u), 0.0, kAbs * u.norm()) << degrees;           // perpendicular to u
    EXPECT_NEAR(f.dot(n.cross(u)), 0.0, kAbs * u.norm()) << degrees;  // in the plane of n and u
    EXPECT_GT(f.y(), 0.0) << degrees;  // pushed up, the side the air presses on, as a kite
  }
  // Face-on and edge-on: none.
  EXPECT_NEAR(triangle_air_force(lift_only, kX0, kX1, kX2, Vec3(0, -4, 0)).force.norm(), 0.0, kAbs);
  EXPECT_NEAR(triangle_air_force(lift_only, kX0, kX1, kX2, Vec3(4, 0, 0)).force.norm(), 0.0, kAbs);
}

TEST(TriangleAirForce, RateBoundsTheVelocityJacobian) {
  // The step's stability rests on rate >= |d force / d u| (operator norm). Central differences with h = 1e-6 m/s
  // on forces of O(10) N: truncation ~ h^2 f''' ~ 1e-11, round-off ~ 1e-16 * 10 / 1e-6 = 1e-9.
  const scene::Air air = air_with(1.2, 1.5, 0.05);
  std::mt19937 rng(7);
  std::normal_distribution<double> normal(0.0, 5.0);
  const double h = 1e-6;
  double worst = 0.0;
  for (int sample = 0; sample < 200; ++sample) {
    const Vec3 u(normal(rng), normal(rng), normal(rng));
    Mat3 jacobian;
    for (int d = 0; d < 3; ++d) {
      Vec3 p = u, q = u;
      p[d] += h;
      q[d] -= h;
      jacobian.col(d) =
          (triangle_air_force(air, kX0, kX1, kX2, p).force - triangle_air_force(air, kX0, kX1, kX2, q).force) / (2 * h);
    }
    const double norm = Eigen::JacobiSVD<Mat3>(jacobian).singularValues()(0);
    const double rate = triangle_air_force(air, kX0, kX1, kX2, u).rate;
    EXPECT_LE(norm, rate + 1e-7) << "sample " << sample;
    worst = std::max(worst, norm / rate);
  }
  // Not a loose bound either: some sample comes within a factor 2.
  EXPECT_GT(worst, 0.5);
}

// A flat 1 m sheet of n x n vertices in the XZ plane, of material m.
scene::Cloth grid_sheet(int n, const scene::Material& m) { return test::grid_cloth("sheet", 1.0, 1.0, n, n, m); }

// A 32 x 32 vertex sheet, 1 m, perturbed out of plane: more than one 512-element block of triangles and vertices.
ClothSystem wavy_sheet() {
  scene::Cloth c = grid_sheet(32, {"", 0.15, 261.0, 105.0, 1.2e-5, 1e-3, 0.3, 3e-4});
  for (Vec3& p : c.positions) p.y() = 0.05 * std::sin(7.0 * p.x()) * std::cos(5.0 * p.z());
  return build_cloth_system({c});
}

Vec3s random_velocities(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 2.0);
  Vec3s v(n);
  for (Vec3& x : v) x = Vec3(normal(rng), normal(rng), normal(rng));
  return v;
}

TEST(Aerodynamics, StillAirNeverAddsEnergy) {
  // Power sum_i f_i . v_i = sum_t F_t . u_t: -k (C_d |u_n|^3 + C_f |u_t|^3) per triangle, and 0 from lift.
  const ClothSystem s = wavy_sheet();
  Aerodynamics air(s, air_with(1.0, 0.5, 0.01));
  Aerodynamics lift(s, air_with(0.0, 2.0, 0.0));
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Vec3s v = random_velocities(s.vertex_count, seed);
    Vec3s f;
    std::vector<double> rate;
    air.forces(s.rest, v, 0.0, f, rate);
    double power = 0.0, scale = 0.0;
    for (int i = 0; i < s.vertex_count; ++i) {
      power += f[i].dot(v[i]);
      scale += f[i].norm() * v[i].norm();
    }
    EXPECT_LT(power, 0.0) << seed;
    lift.forces(s.rest, v, 0.0, f, rate);
    double lift_power = 0.0, lift_scale = 0.0;
    for (int i = 0; i < s.vertex_count; ++i) {
      lift_power += f[i].dot(v[i]);
      lift_scale += f[i].norm() * v[i].norm();
    }
    ASSERT_GT(lift_scale, 0.0);
    // Random vertex velocities differ from their triangles' means, so each term is not zero, only the sum
    // over a triangle's corners of F/3 . v_i = F . mean(v) is: round-off ~1e-16 of the summed magnitudes.
    EXPECT_NEAR(lift_power, 0.0, 1e-12 * lift_scale) << seed;
  }
}

TEST(Aerodynamics, SameBitsAtOneAndTwoThreads) {
  const ClothSystem s = wavy_sheet();
  ASSERT_GT(s.triangles.size(), 1024u);
  scene::Air a = air_with(1.0, 0.5, 0.01);
  a.wind = {{0.0, Vec3(3, 0, 1)}};
  Aerodynamics air(s, a);
  const Vec3s v = random_velocities(s.vertex_count, 3);
  Vec3s f1, f2;
  std::vector<double> r1, r2;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    air.forces(s.rest, v, 0.0, f1, r1);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    air.forces(s.rest, v, 0.0, f2, r2);
  }
  for (int i = 0; i < s.vertex_count; ++i) {
    ASSERT_TRUE(f1[i] == f2[i]) << "vertex " << i;
    ASSERT_TRUE(r1[i] == r2[i]) << "vertex " << i;
  }
}

TEST(Aerodynamics, RatePerMassBoundsAnExplicitDragStep) {
  // A flat sheet held face-on in a 30 m/s wind: the same acceleration everywhere, and with drag alone d_i / m_i =
  // rho C_d |u_n| / mu for every vertex (rate 2 k C_d |u_n| over mass mu A, both lumped by thirds).
  const ClothSystem s =
      build_cloth_system({grid_sheet(6, {"", 0.03, 30.0, 10.0, 1e-7, 1e-2, 0.3, 2e-4})});  // 0.03 kg/m^2
  scene::Air a = air_with(1.0, 0.0, 0.0);
  a.wind = {{0.0, Vec3(0, 30, 0)}, {1.0, Vec3(0, 60, 0)}};
  Aerodynamics air(s, a);
  const Vec3s still(s.vertex_count, Vec3::Zero());
  // Round-off of sums of thirds: 1e-12 rel.
  const double at_rest = air.max_rate_per_mass(s.rest, still, 0.0, 0.0);
  EXPECT_NEAR(at_rest, 1.2 * 30.0 / 0.03, 1e-12 * 1200.0);
  // The wind later in the interval counts too: 45 m/s at t = 0.5 s.
  EXPECT_NEAR(air.max_rate_per_mass(s.rest, still, 0.0, 0.5), 1.2 * 45.0 / 0.03, 1e-12 * 1800.0);
  // One explicit step of h = 1 / rate adds h F / m = 15 m/s: half the relative velocity (the rate is the tangent
  // 2 F / u of the quadratic law), so the drag cannot reverse it.
  Vec3s f(s.vertex_count, Vec3::Zero());
  air.add_forces(s.rest, still, 0.0, f);
  const double h = 1.0 / at_rest;
  for (int i = 0; i < s.vertex_count; ++i) {
    const Vec3 dv = h * f[i] / s.mass[i];
    EXPECT_NEAR(dv.y(), 15.0, 1e-12 * 15.0) << i;
    EXPECT_NEAR(std::hypot(dv.x(), dv.z()), 0.0, 1e-12 * 15.0) << i;
  }
  // Lift's Jacobian is not zero face-on (it tilts the force as the plate slides), so the default coefficients bound
  // a larger rate: rho (C_d + C_l) |u| / mu, plus C_f's part, 0 face-on.
  scene::Air defaults;
  defaults.wind = a.wind;
  EXPECT_NEAR(Aerodynamics(s, defaults).max_rate_per_mass(s.rest, still, 0.0, 0.0), 1.2 * 1.5 * 30.0 / 0.03,
              1e-12 * 1800.0);
  // Still air and no motion: no bound.
  EXPECT_EQ(Aerodynamics(s, scene::Air()).max_rate_per_mass(s.rest, still, 0.0, 1.0), 0.0);
}

TEST(Wind, KeysInterpolateLinearlyAndHoldOutside) {
  scene::Air a;
  a.wind = {{1.0, Vec3(0, 0, 0)}, {3.0, Vec3(4, 0, -2)}, {4.0, Vec3(4, 1, -2)}};
  EXPECT_TRUE(wind_velocity(a, 0.0) == Vec3(0, 0, 0));
  EXPECT_NEAR((wind_velocity(a, 2.0) - Vec3(2, 0, -1)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((wind_velocity(a, 3.5) - Vec3(4, 0.5, -2)).norm(), 0.0, 1e-15);
  EXPECT_TRUE(wind_velocity(a, 10.0) == Vec3(4, 1, -2));
  EXPECT_TRUE(wind_velocity(scene::Air(), 5.0) == Vec3::Zero());  // still air by default
}

TEST(Wind, GustsAreBoundedSmoothSeededAndVary) {
  scene::Air a;
  a.wind = {{0.0, Vec3(5, 0, 0)}};
  a.gusts.amplitude = Vec3(2.0, 0.0, 0.5);
  a.gusts.time_scale = 0.5;
  a.gusts.seed = 11;
  double lo = 1e300, hi = -1e300, largest_jump = 0.0;
  Vec3 last = wind_velocity(a, 0.0);
  const double dt = 1e-3;  // s
  for (double t = dt; t < 20.0; t += dt) {
    const Vec3 w = wind_velocity(a, t);
    EXPECT_TRUE(w == wind_velocity(a, t));  // a pure function of time
    EXPECT_EQ(w.y(), 0.0);                  // no amplitude on y
    lo = std::min(lo, w.x());
    hi = std::max(hi, w.x());
    largest_jump = std::max(largest_jump, (w - last).norm());
    EXPECT_LE(std::abs(w.z()), 0.5);
    last = w;
  }
  EXPECT_GE(lo, 3.0);
  EXPECT_LE(hi, 7.0);
  EXPECT_GT(hi - lo, 2.0);  // it does gust: 40 independent values over 20 s span most of [-2, 2]
  // Smooth: the quintic blend's slope is at most 15/8 per time scale times the step between two lattice values
  // (at most 2), so per axis |dw/dt| <= amplitude * 3.75 / 0.5 s: 15 m/s^2 on x, 3.75 m/s^2 on z; over 1 ms at
  // most 18.75 mm/s together.
  EXPECT_LE(largest_jump, (15.0 + 3.75) * dt);
  // Another seed, another gust.
  scene::Air b = a;
  b.gusts.seed = 12;
  EXPECT_GT((wind_velocity(a, 3.3) - wind_velocity(b, 3.3)).norm(), 0.0);
  // The noise itself: at the integers, the lattice values; in [-1, 1] in between.
  for (double s = -3.0; s < 3.0; s += 0.01) EXPECT_LE(std::abs(gust_noise(5, 0, s)), 1.0);
}

}  // namespace
}  // namespace weft::model
