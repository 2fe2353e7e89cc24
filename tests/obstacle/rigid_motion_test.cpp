// RigidMotion: key interpolation, holding outside the keys, slerp, and velocity against central differences.
#include "weft/obstacle/rigid_motion.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "near.hpp"
#include "weft/core/check.hpp"

namespace weft::obstacle {
namespace {

using test::is_near;
using test::key;
using test::Tol;

constexpr double kPi = 3.14159265358979323846;

// Positions of a few metres through a slerp (acos, sin, one normalisation) and two quaternion rotations: a few
// tens of roundings of relative size eps = 2.2e-16, so errors ~1e-14 m; 1e-12 leaves a 100x margin.
constexpr Tol kRoundOff{1e-12, 1e-12};

// Central difference in time with h = 1e-5 s: truncation h^2/6 |x'''|, and within a segment T is linear and
// |x'''| = |omega|^3 |x - (p + T)| <= (pi/2 rad/s)^3 * 4.2 m ~ 16 m/s^3 in these tests, so <= 3e-10 m/s;
// round-off eps |x| / h ~ 2.2e-16 * 4 m / 1e-5 s ~ 1e-10 m/s. The bound 1e-9 m/s (abs, plus rel 1e-9) covers both
// (measured errors are <= 1e-10 m/s).
constexpr double kDt = 1e-5;
constexpr Tol kCentralDifference{1e-9, 1e-9};

// t = 1: rest; t = 3: 2 m along x and 90 degrees about y; t = 4: 1 m further up, same rotation.
scene::Motion three_keys() {
  scene::Motion m;
  m.keys = {key(1.0, Vec3::Zero(), Vec3::Zero()), key(3.0, Vec3(2, 0, 0), Vec3(0, 90, 0)),
            key(4.0, Vec3(2, 1, 0), Vec3(0, 90, 0))};
  return m;
}

const Vec3 kPivot(1.0, 0.0, 0.0);

// Central difference of the trajectory of the material point that starts at x0.
Vec3 trajectory_derivative(const RigidMotion& m, const Vec3& x0, double t) {
  return (m.point(x0, t + kDt) - m.point(x0, t - kDt)) / (2.0 * kDt);
}

TEST(RigidMotion, StaticMotionIsIdentityOffsetWithZeroVelocity) {
  Pose base{euler_degrees_to_quat(Vec3(10, 20, 30)), Vec3(0.5, -1, 2)};
  const RigidMotion m(scene::Motion{}, base, base.translation);
  EXPECT_TRUE(m.is_static());
  const Vec3 x(0.3, 0.7, -2.0);
  for (double t : {-1.0, 0.0, 2.5}) {
    EXPECT_TRUE(is_near(m.point(x, t), x, kRoundOff));
    EXPECT_TRUE(is_near(m.velocity(x, t), Vec3::Zero(), kRoundOff));
    EXPECT_TRUE(is_near(m.pose(t).apply(x), base.apply(x), kRoundOff));
    EXPECT_TRUE(is_near(m.offset(t).apply(x), x, kRoundOff));
  }
}

TEST(RigidMotion, DefaultIsStaticAtIdentity) {
  const RigidMotion m;
  EXPECT_TRUE(m.is_static());
  EXPECT_TRUE(is_near(m.pose(1.0).apply(Vec3(1, 2, 3)), Vec3(1, 2, 3), kRoundOff));
}

TEST(RigidMotion, KeyedMotionIsNotStatic) { EXPECT_FALSE(RigidMotion(three_keys(), Pose{}, kPivot).is_static()); }

TEST(RigidMotion, PointAtKeysBetweenKeysBeforeAndAfter) {
  const RigidMotion m(three_keys(), Pose{}, kPivot);
  const Vec3 x0(2.0, 0.0, 0.0);  // 1 m from the pivot along +x
  const double c = std::sqrt(0.5);
  // Before the first key and at it: the first key's offset (rest).
  EXPECT_TRUE(is_near(m.point(x0, -5.0), x0, kRoundOff));
  EXPECT_TRUE(is_near(m.point(x0, 1.0), x0, kRoundOff));
  // Half way through the first segment: T = (1, 0, 0), 45 degrees about y turns +x to (c, 0, -c).
  EXPECT_TRUE(is_near(m.point(x0, 2.0), Vec3(1.0 + c, 0, -c) + Vec3(1, 0, 0), kRoundOff));
  // At the second key: 90 degrees about y turns +x to -z.
  EXPECT_TRUE(is_near(m.point(x0, 3.0), Vec3(3, 0, -1), kRoundOff));
  // Translation only in the last segment, linear.
  EXPECT_TRUE(is_near(m.point(x0, 3.25), Vec3(3, 0.25, -1), kRoundOff));
  EXPECT_TRUE(is_near(m.point(x0, 3.5), Vec3(3, 0.5, -1), kRoundOff));
  // At and after the last key: the last key's offset.
  EXPECT_TRUE(is_near(m.point(x0, 4.0), Vec3(3, 1, -1), kRoundOff));
  EXPECT_TRUE(is_near(m.point(x0, 40.0), Vec3(3, 1, -1), kRoundOff));
}

TEST(RigidMotion, TranslationIsLinearBetweenKeys) {
  scene::Motion motion;
  motion.keys = {key(0.0, Vec3(1, 2, 3), Vec3::Zero()), key(2.0, Vec3(-1, 6, 3), Vec3::Zero())};
  const RigidMotion m(motion, Pose{}, Vec3::Zero());
  const Vec3 x0(0.5, 0.5, 0.5);
  EXPECT_TRUE(is_near(m.point(x0, 0.5), x0 + Vec3(0.5, 3, 3), kRoundOff));
  EXPECT_TRUE(is_near(m.point(x0, -1.0), x0 + Vec3(1, 2, 3), kRoundOff));  // holds the first key's offset
  EXPECT_TRUE(is_near(m.point(x0, 3.0), x0 + Vec3(-1, 6, 3), kRoundOff));  // holds the last key's offset
}

TEST(RigidMotion, SingleKeyHoldsItsOffset) {
  scene::Motion motion;
  motion.keys = {key(1.0, Vec3(0, 1, 0), Vec3(0, 0, 90))};
  const RigidMotion m(motion, Pose{}, Vec3::Zero());
  for (double t : {0.0, 1.0, 2.0}) {
    EXPECT_TRUE(is_near(m.point(Vec3(1, 0, 0), t), Vec3(0, 2, 0), kRoundOff));
    EXPECT_TRUE(is_near(m.velocity(Vec3(1, 0, 0), t), Vec3::Zero(), kRoundOff));
  }
}

TEST(RigidMotion, SlerpOfNinetyDegreeKeyAtHalfTimeIsFortyFiveDegrees) {
  scene::Motion motion;
  motion.keys = {key(0.0, Vec3::Zero(), Vec3::Zero()), key(2.0, Vec3::Zero(), Vec3(0, 0, 90))};
  const RigidMotion m(motion, Pose{}, Vec3::Zero());
  const Quat q = m.pose(1.0).rotation;
  EXPECT_TRUE(is_near(q.angularDistance(Quat::Identity()), kPi / 4.0, kRoundOff));
  const Eigen::AngleAxisd aa(q);
  EXPECT_TRUE(is_near(aa.axis(), Vec3::UnitZ(), kRoundOff));
  const double c = std::sqrt(0.5);
  EXPECT_TRUE(is_near(m.point(Vec3(1, 0, 0), 1.0), Vec3(c, c, 0), kRoundOff));
}

TEST(RigidMotion, SlerpTakesTheShortestPath) {
  // 270 degrees about z is -90 degrees the short way: half way is -45 degrees.
  scene::Motion motion;
  motion.keys = {key(0.0, Vec3::Zero(), Vec3::Zero()), key(1.0, Vec3::Zero(), Vec3(0, 0, 270))};
  const RigidMotion m(motion, Pose{}, Vec3::Zero());
  const double c = std::sqrt(0.5);
  EXPECT_TRUE(is_near(m.point(Vec3(1, 0, 0), 0.5), Vec3(c, -c, 0), kRoundOff));
  // omega = -pi/2 rad/s about z, consistent with the path.
  EXPECT_TRUE(is_near(m.velocity(Vec3(1, 0, 0), 0.0), Vec3(0, -kPi / 2.0, 0), kRoundOff));
  const Vec3 x0(0.3, -0.8, 0.4);
  const Vec3 x = m.point(x0, 0.4);
  EXPECT_TRUE(is_near(m.velocity(x, 0.4), trajectory_derivative(m, x0, 0.4), kCentralDifference));
}

TEST(RigidMotion, VelocityIsTheTimeDerivativeOfPointInsideSegments) {
  // A base placement and a pivot away from the origin, and keys that both translate and rotate about all axes.
  scene::Motion motion;
  motion.keys = {key(0.0, Vec3::Zero(), Vec3::Zero()), key(1.0, Vec3(0.5, -0.2, 1.0), Vec3(30, -45, 60)),
                 key(2.5, Vec3(-1.0, 0.3, 0.0), Vec3(-20, 80, 10))};
  const Pose base{euler_degrees_to_quat(Vec3(5, 15, -25)), Vec3(1, 2, -1)};
  const RigidMotion m(motion, base, base.translation);
  for (const Vec3& x0 : {Vec3(1, 2, -1), Vec3(2.5, 1.0, 0.0), Vec3(-0.5, 3.0, -2.0)}) {
    for (double t : {0.3, 0.77, 1.2, 2.0}) {
      const Vec3 x = m.point(x0, t);
      EXPECT_TRUE(is_near(m.velocity(x, t), trajectory_derivative(m, x0, t), kCentralDifference))
          << "x0 = " << x0.transpose() << ", t = " << t;
    }
  }
}

TEST(RigidMotion, VelocityOfThreeKeysInEachSegment) {
  const RigidMotion m(three_keys(), Pose{}, kPivot);
  for (const Vec3& x0 : {Vec3(2, 0, 0), Vec3(-1, 2, 3), Vec3(1, 0, 0)}) {
    for (double t : {1.4, 2.9, 3.6}) {
      const Vec3 x = m.point(x0, t);
      EXPECT_TRUE(is_near(m.velocity(x, t), trajectory_derivative(m, x0, t), kCentralDifference))
          << "x0 = " << x0.transpose() << ", t = " << t;
    }
  }
}

TEST(RigidMotion, VelocityAtKeyTimesUsesTheSegmentStartingThere) {
  const RigidMotion m(three_keys(), Pose{}, kPivot);
  const Vec3 x(2.0, 0.0, 0.0);  // at t = 1 this is 1 m from the pivot along +x
  // First segment: T' = (1, 0, 0) m/s, omega = (pi/2 rad) / (2 s) about +y; omega x (1, 0, 0) = -pi/4 z.
  EXPECT_TRUE(is_near(m.velocity(x, 1.0), Vec3(1, 0, -kPi / 4.0), kRoundOff));
  // At t = 3 the pure translation segment starts: every point moves at (0, 1, 0) m/s.
  EXPECT_TRUE(is_near(m.velocity(Vec3(3, 0, -1), 3.0), Vec3(0, 1, 0), kRoundOff));
  EXPECT_TRUE(is_near(m.velocity(Vec3(-7, 4, 2), 3.0), Vec3(0, 1, 0), kRoundOff));
  // At the last key and outside the keys the body rests.
  EXPECT_TRUE(is_near(m.velocity(x, 4.0), Vec3::Zero(), kRoundOff));
  EXPECT_TRUE(is_near(m.velocity(x, 0.5), Vec3::Zero(), kRoundOff));
  EXPECT_TRUE(is_near(m.velocity(x, 9.0), Vec3::Zero(), kRoundOff));
}

TEST(RigidMotion, PoseComposesTheOffsetWithTheBasePlacement) {
  const Pose base{euler_degrees_to_quat(Vec3(10, 20, 30)), Vec3(0.5, -1, 2)};
  const RigidMotion m(three_keys(), base, Vec3(0.2, 0.1, 0.0));
  for (double t : {0.0, 1.5, 2.0, 3.7, 5.0}) {
    for (const Vec3& local : {Vec3::Zero().eval(), Vec3(1, -2, 0.5), Vec3(0.3, 0.3, -0.9)}) {
      EXPECT_TRUE(is_near(m.pose(t).apply(local), m.point(base.apply(local), t), kRoundOff)) << "t = " << t;
      EXPECT_TRUE(is_near(m.offset(t).apply(base.apply(local)), m.point(base.apply(local), t), kRoundOff));
    }
  }
}

TEST(RigidMotion, RejectsKeysOutOfOrderOrAtTheSameTime) {
  scene::Motion unsorted;
  unsorted.keys = {key(1.0, Vec3::Zero(), Vec3::Zero()), key(0.5, Vec3::Zero(), Vec3::Zero())};
  EXPECT_THROW(RigidMotion(unsorted, Pose{}, Vec3::Zero()), InternalError);
  scene::Motion duplicate;
  duplicate.keys = {key(1.0, Vec3::Zero(), Vec3::Zero()), key(1.0, Vec3(1, 0, 0), Vec3::Zero())};
  EXPECT_THROW(RigidMotion(duplicate, Pose{}, Vec3::Zero()), InternalError);
}

TEST(RigidMotion, MaxSpeedBoundsAndMatchesTheSampledMaximum) {
  // Translating and turning about all axes, with a base placement and a pivot away from the origin.
  scene::Motion motion;
  motion.keys = {key(0.0, Vec3::Zero(), Vec3::Zero()), key(1.0, Vec3(0.5, -0.2, 1.0), Vec3(30, -45, 60)),
                 key(2.5, Vec3(-1.0, 0.3, 0.0), Vec3(-20, 80, 10))};
  const Pose base{euler_degrees_to_quat(Vec3(5, 15, -25)), Vec3(1, 2, -1)};
  const RigidMotion m(motion, base, base.translation);
  const Box3 reach(Vec3(-0.5, 0.5, -2.5), Vec3(2.0, 3.0, 0.5));
  // Brute force: the speed of the material point at each of 9^3 world points of the box (corners included) at
  // 201 times of the interval (ends included).
  const auto sampled_max = [&](double t0, double t1) {
    constexpr int kPoints = 9, kTimes = 201;
    double speed = 0.0;
    for (int it = 0; it < kTimes; ++it) {
      const double t = t0 + (t1 - t0) * it / (kTimes - 1);
      for (int i = 0; i < kPoints; ++i)
        for (int j = 0; j < kPoints; ++j)
          for (int k = 0; k < kPoints; ++k) {
            const Vec3 f(double(i) / (kPoints - 1), double(j) / (kPoints - 1), double(k) / (kPoints - 1));
            const Vec3 x = reach.min() + f.cwiseProduct(reach.sizes());
            speed = std::max(speed, m.velocity(x, t).norm());
          }
    }
    return speed;
  };
  // Inside the first segment, across the middle key, partly before the first key, partly after the last one.
  for (const auto& [t0, t1] : {std::pair{0.2, 0.8}, {0.7, 1.9}, {-1.0, 0.5}, {2.0, 3.0}, {0.0, 2.5}}) {
    const double bound = m.max_speed(reach, t0, t1), sampled = sampled_max(t0, t1);
    ASSERT_GT(sampled, 0.1) << "[" << t0 << ", " << t1 << "]";  // the interval does move the body
    // An upper bound: >= every sample, up to the round-off of one velocity (kRoundOff).
    EXPECT_GE(bound, sampled - (kRoundOff.abs + kRoundOff.rel * sampled)) << "[" << t0 << ", " << t1 << "]";
    // And tight: the maximum sits at a box corner at an end of a segment's part of the interval, which the
    // sampling hits except where a key falls inside (the segment's end speed is then its limit from the left,
    // approached by samples within (t1 - t0) / 200 of it). 1% (the bound) covers that.
    EXPECT_LE(bound, 1.01 * sampled) << "[" << t0 << ", " << t1 << "]";
  }
  // Outside the keys the body rests, and a static motion never moves.
  EXPECT_TRUE(is_near(m.max_speed(reach, 3.0, 4.0), 0.0, kRoundOff));
  EXPECT_TRUE(is_near(m.max_speed(reach, -2.0, -1.0), 0.0, kRoundOff));
  EXPECT_TRUE(is_near(RigidMotion().max_speed(reach, 0.0, 1.0), 0.0, kRoundOff));
}

}  // namespace
}  // namespace weft::obstacle
