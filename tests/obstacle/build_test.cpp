// make_obstacles: one analytic obstacle per scene entry, in order, moving about its placement's translation.
#include "weft/obstacle/build.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "near.hpp"
#include "weft/obstacle/analytic.hpp"

namespace weft::obstacle {
namespace {

using test::is_near;
using test::Tol;

// A few roundings of O(1) m values (a slerp, two quaternion rotations): errors ~1e-15 m, 1000x below the bound.
constexpr Tol kRoundOff{1e-12, 1e-12};

scene::Obstacle entry(const std::string& name, scene::Shape::Kind kind, const Pose& placement) {
  scene::Obstacle o;
  o.name = name;
  o.pointer = "/obstacles/" + name;
  o.shape.kind = kind;
  o.shape.radius = 0.5;
  o.shape.size = Vec3(2.0, 1.0, 4.0);
  o.placement = placement;
  return o;
}

TEST(MakeObstacles, EmptySceneGivesNoObstacles) { EXPECT_TRUE(make_obstacles(scene::Scene{}).empty()); }

TEST(MakeObstacles, OneAnalyticObstaclePerEntryInOrder) {
  scene::Scene s;
  s.obstacles.push_back(entry("floor", scene::Shape::Kind::kPlane, Pose{}));
  s.obstacles.push_back(entry("ball", scene::Shape::Kind::kSphere, Pose{Quat::Identity(), Vec3(0, 1, 0)}));
  s.obstacles.push_back(entry("crate", scene::Shape::Kind::kBox, Pose{Quat::Identity(), Vec3(3, 0.5, 0)}));
  const Obstacles out = make_obstacles(s);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0]->name(), "floor");
  EXPECT_EQ(out[1]->name(), "ball");
  EXPECT_EQ(out[2]->name(), "crate");
  const scene::Shape::Kind kinds[] = {scene::Shape::Kind::kPlane, scene::Shape::Kind::kSphere,
                                      scene::Shape::Kind::kBox};
  for (int i = 0; i < 3; ++i) {
    const auto* a = dynamic_cast<const AnalyticObstacle*>(out[i].get());
    ASSERT_NE(a, nullptr);
    EXPECT_TRUE(a->shape().kind == kinds[i]) << i;
    EXPECT_TRUE(a->motion().is_static());
  }
  // Each is where its placement puts it: 2 m above the floor, 1 m above the ball's top, 1 m in front of the crate.
  EXPECT_TRUE(is_near(out[0]->sample(Vec3(0, 2, 0), 0.0).phi, 2.0, kRoundOff));
  EXPECT_TRUE(is_near(out[1]->sample(Vec3(0, 2.5, 0), 0.0).phi, 1.0, kRoundOff));
  EXPECT_TRUE(is_near(out[2]->sample(Vec3(3, 0.5, 3), 0.0).phi, 1.0, kRoundOff));
}

TEST(MakeObstacles, MotionTurnsAboutThePlacementTranslation) {
  // A (2, 1, 4) box centred at (1, 2, 3), turning 90 degrees about y over 1 s about its own centre: the point
  // 3 m along +z from the centre is 1 m outside at t = 0 (half size 2) and 2 m outside at t = 1 (half size 1).
  scene::Scene s;
  s.obstacles.push_back(entry("crate", scene::Shape::Kind::kBox, Pose{Quat::Identity(), Vec3(1, 2, 3)}));
  scene::MotionKey k0, k1;
  k1.time = 1.0;
  k1.rotate = Vec3(0, 90, 0);
  s.obstacles[0].motion.keys = {k0, k1};
  const Obstacles out = make_obstacles(s);
  ASSERT_EQ(out.size(), 1u);
  const auto* a = dynamic_cast<const AnalyticObstacle*>(out[0].get());
  ASSERT_NE(a, nullptr);
  EXPECT_FALSE(a->motion().is_static());
  EXPECT_TRUE(is_near(a->motion().pivot(), Vec3(1, 2, 3), kRoundOff));
  const Vec3 x(1, 2, 6);
  EXPECT_TRUE(is_near(out[0]->sample(x, 0.0).phi, 1.0, kRoundOff));
  EXPECT_TRUE(is_near(out[0]->sample(x, 1.0).phi, 2.0, kRoundOff));
  // The centre stays put.
  EXPECT_TRUE(is_near(a->motion().pose(0.5).translation, Vec3(1, 2, 3), kRoundOff));
}

}  // namespace
}  // namespace weft::obstacle
