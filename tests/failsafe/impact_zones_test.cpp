// Rigid impact zones: momentum kept to round-off, rigid motion left alone, and the failsafe loop separating two
// sheets that would pass through each other.
#include "weft/failsafe/impact_zones.hpp"

#include <gtest/gtest.h>

#include <random>

#include "weft/collision/step_collisions.hpp"

namespace weft::failsafe {
using namespace weft::proximity;
using namespace weft::collision;
namespace {

struct Momenta {
  Vec3 linear = Vec3::Zero(), angular = Vec3::Zero();  // angular about the origin
};

Momenta momenta(const Vec3s& x, const Vec3s& v, const std::vector<double>& m, const std::vector<int>& zone) {
  Momenta p;
  for (int i : zone) {
    p.linear += m[i] * v[i];
    p.angular += m[i] * x[i].cross(v[i]);
  }
  return p;
}

TEST(ImpactZones, KeepLinearAndAngularMomentumToRoundOff) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.1, 2.0);
  const int n = 40;
  Vec3s x(n), v(n);
  std::vector<double> m(n);
  for (int i = 0; i < n; ++i) {
    x[i] = Vec3(u(rng), u(rng), u(rng)) + Vec3(3, -1, 2);
    v[i] = Vec3(u(rng), u(rng), u(rng)) * 5.0;
    m[i] = 1e-4 * pos(rng);
  }
  std::vector<int> zone(n);
  for (int i = 0; i < n; ++i) zone[i] = i;
  const Momenta before = momenta(x, v, m, zone);
  make_rigid(zone, x, m, v);
  const Momenta after = momenta(x, v, m, zone);
  // Sums of 40 terms of ~1e-3 kg m/s (and ~4e-3 kg m^2/s about the origin): round-off ~1e-17; 1e-15 bounds it.
  EXPECT_LT((after.linear - before.linear).norm(), 1e-15);
  EXPECT_LT((after.angular - before.angular).norm(), 1e-15);
  // And the motion is now rigid: every pair keeps its distance to first order.
  for (int i = 1; i < n; ++i) EXPECT_NEAR((v[i] - v[0]).dot(x[i] - x[0]), 0.0, 1e-12) << i;
}

TEST(ImpactZones, LeaveARigidMotionAsItIs) {
  const Vec3s x = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const Vec3 omega(0.3, -0.2, 0.5), velocity(1, 2, 3);
  Vec3s v;
  for (const Vec3& p : x) v.push_back(velocity + omega.cross(p));
  const Vec3s before = v;
  make_rigid({0, 1, 2, 3}, x, {1.0, 2.0, 3.0, 4.0}, v);
  for (int i = 0; i < 4; ++i) EXPECT_LT((v[i] - before[i]).norm(), 1e-14) << i;
}

TEST(ImpactZones, CollinearZoneKeepsItsMomentum) {
  const Vec3s x = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  Vec3s v = {{0, 1, 0}, {0, 0, 0}, {0, -1, 0.5}};
  const std::vector<double> m = {1.0, 1.0, 1.0};
  const Momenta before = momenta(x, v, m, {0, 1, 2});
  make_rigid({0, 1, 2}, x, m, v);
  const Momenta after = momenta(x, v, m, {0, 1, 2});
  EXPECT_LT((after.linear - before.linear).norm(), 1e-14);
  EXPECT_LT((after.angular - before.angular).norm(), 1e-14);
}

TEST(ImpactZones, AZoneOnTheGroundKeepsItsHorizontalMomentumAndStaysOut) {
  // Two layers of a fold 1 mm apart: the lower three vertices rest on the ground (held, normal +y, at rest after
  // obstacle contact), the upper three fall onto them at 1 m/s and slide sideways at 0.5 m/s, with spin. The
  // ground's impulses are vertical, so the zone's momentum along x and z stays to round-off (1e-15 kg m/s, terms
  // of 1e-4), and no held vertex moves down (1e-9 m/s of the 1 m/s scale, the solver's tolerance).
  const Vec3s x = {{0, 0, 0}, {0.1, 0, 0}, {0, 0, 0.1}, {0.02, 0.001, 0.01}, {0.12, 0.001, 0.0}, {0.0, 0.001, 0.11}};
  Vec3s v = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0.5, -1.0, 0.1}, {0.4, -1.0, 0.0}, {0.5, -0.9, -0.1}};
  const std::vector<double> m = {1e-4, 2e-4, 1e-4, 1e-4, 1e-4, 3e-4};
  const Vec3 up(0, 1, 0);
  const Vec3s held = {up, up, up, Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  const std::vector<int> zone = {0, 1, 2, 3, 4, 5};
  const Momenta before = momenta(x, v, m, zone);
  make_rigid(zone, x, m, v, held);
  const Momenta after = momenta(x, v, m, zone);
  EXPECT_NEAR(after.linear.x(), before.linear.x(), 1e-15);
  EXPECT_NEAR(after.linear.z(), before.linear.z(), 1e-15);
  EXPECT_GT(after.linear.y(), before.linear.y());  // the ground stopped the fall
  for (int i = 0; i < 3; ++i) EXPECT_GE(v[i].y(), -1e-9) << i;
  for (int i = 1; i < 6; ++i) EXPECT_NEAR((v[i] - v[0]).dot(x[i] - x[0]), 0.0, 1e-12) << i;  // still rigid
}

TEST(ImpactZones, APinnedZoneIgnoresTheGround) {
  // A pin's motion wins: a zone with a vertex of kPinnedMass moves as it would without the obstacle.
  const Vec3s x = {{0, 0, 0}, {0.1, 0, 0}, {0, 0.1, 0}};
  const Vec3s v0 = {{0, -1, 0}, {0, 0, 0}, {0, 0, 0}};
  const std::vector<double> m = {kPinnedMass, 1e-4, 1e-4};
  Vec3s free = v0, held = v0;
  make_rigid({0, 1, 2}, x, m, free);
  make_rigid({0, 1, 2}, x, m, held, {Vec3::Zero(), Vec3(0, 1, 0), Vec3::Zero()});
  EXPECT_LT(free[1].y(), -0.1);  // the ground would have something to do (-0.5 m/s)
  for (int i = 0; i < 3; ++i) EXPECT_EQ(held[i], free[i]) << i;
}

TEST(ImpactZones, TheFailsafeStopsTwoSheetsPassingThroughEachOther) {
  // Two 3 x 3 vertex patches 1 cm apart, closing at 2 m/s over a 10 ms step: they would cross by 1 cm.
  Vec3s x, v;
  Tris t;
  for (int sheet = 0; sheet < 2; ++sheet) {
    const int base = static_cast<int>(x.size());
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        x.push_back(Vec3(0.05 * i + 0.01 * sheet, 0.01 * sheet, 0.05 * j + 0.013 * sheet));
        v.push_back(Vec3(0, sheet == 0 ? 1.0 : -1.0, 0));
      }
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) {
        const int a = base + 3 * i + j;
        t.push_back({a, a + 3, a + 1});
        t.push_back({a + 1, a + 3, a + 4});
      }
  }
  const std::vector<double> m(x.size(), 1e-4);
  std::vector<int> all(x.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = int(i);
  const Momenta before = momenta(x, v, m, all);
  Vec3s x1(x.size());
  for (size_t i = 0; i < x.size(); ++i) x1[i] = x[i] + 0.01 * v[i];
  ASSERT_FALSE(step_collisions(x, x1, t, 0.0).vertex_face.empty());  // the setup does collide
  PairCache cache(t, x, 0.01);
  const ZoneReport r = resolve_with_impact_zones(cache, x, m, {}, 0.01, 0.0, 10, v);
  EXPECT_TRUE(r.is_resolved);
  EXPECT_GE(r.iterations, 1);
  EXPECT_EQ(r.zones, 1);  // the two patches move as one
  const Momenta after = momenta(x, v, m, all);
  EXPECT_LT((after.linear - before.linear).norm(), 1e-15);
  EXPECT_LT((after.angular - before.angular).norm(), 1e-15);
}

}  // namespace
}  // namespace weft::failsafe
