// Interface forecasting and friction of the obstacle contact stage.
#include "weft/response/obstacle_contact.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "weft/obstacle/analytic.hpp"

namespace weft::response {
namespace {

TEST(ForecastDistance, IsAMonotoneMapOfTheBandOntoOffsetTau) {
  const double offset = 3e-4, tau = 6e-4;
  // Identity outside the band, exactly.
  EXPECT_EQ(forecast_distance(7e-4, offset, tau), 7e-4);
  EXPECT_NEAR(forecast_distance(tau, offset, tau), tau, 1e-18);  // m(tau) = tau, to round-off
  // Everything deeper ends at least `offset` outside, order kept: strictly increasing while the exponential
  // is resolvable against the offset (depths to 30 bands, 9 mm here), non-decreasing beyond.
  double previous = -1.0;
  for (double phi = -1.0; phi <= tau; phi += 1e-6) {
    const double m = forecast_distance(phi, offset, tau);
    EXPECT_GE(m, offset);
    EXPECT_LE(m, tau);
    if (phi > tau - 30 * (tau - offset)) {
      EXPECT_GT(m, previous) << "phi " << phi;
    } else {
      EXPECT_GE(m, previous) << "phi " << phi;
    }
    previous = m;
  }
  const double h = 1e-9;  // central difference of a smooth map: O(h^2 / band) ~ 1e-15
  const double slope =
      (forecast_distance(tau - 0.5 * h, offset, tau) - forecast_distance(tau - 1.5 * h, offset, tau)) / h;
  EXPECT_NEAR(slope, 1.0, 1e-5);
  // Deep points approach the offset from above (the fold layers stay ordered, never flattened to one value).
  EXPECT_GT(forecast_distance(-1e-3, offset, tau), forecast_distance(-2e-3, offset, tau));
}

// One free vertex of mass 1e-3 kg above a plane at y = 0.
struct OnePoint {
  model::ClothSystem system;
  obstacle::Obstacles obstacles;
  OnePoint() {
    system.vertex_count = 1;
    system.mass = {1e-3};
    system.thickness = {3e-4};
    system.friction = {0.5};
    system.is_pinned = {0};
    scene::Shape plane;
    obstacles.push_back(std::make_unique<obstacle::AnalyticObstacle>("floor", plane, obstacle::RigidMotion()));
  }
};

TEST(ObstacleContact, StopsTheApproachAndAppliesCoulombFriction) {
  OnePoint p;
  ContactMemory memory;
  memory.reset(1, 1);
  const double dt = 1e-3;
  const Vec3s x = {Vec3(0, 1e-3, 0)};
  // Approaching at 2 m/s, sliding at 3 m/s: predicted depth -1e-3 m, far below the band.
  Vec3s v = {Vec3(3.0, -2.0, 0)};
  respond_to_obstacles(p.system, p.obstacles, {ContactSettings{}}, x, dt, dt, {}, memory, v);
  const double target = forecast_distance(1e-3 - 2e-3, 3e-4, 6e-4);
  // The approach ends (inelastic): the point would stay at 1 mm, above its target 0.3+ mm, so nothing is pushed
  // and the normal velocity is zero. Seed equation 3.12 removes mu * 2 m/s = 1 m/s of the sliding.
  EXPECT_GT(x[0].y(), target);
  EXPECT_NEAR(v[0].y(), 0.0, 1e-12);
  EXPECT_NEAR(v[0].x(), 3.0 - 0.5 * 2.0, 1e-12);
  EXPECT_EQ(memory.push[0], Vec3::Zero());
  EXPECT_EQ(unresolved_contacts(memory), 0);
}

TEST(ObstacleContact, ProjectionLandsExactlyOnTheThickness) {
  // Plain projection, the baseline: just the normal change that lands on the thickness; that part is inelastic.
  OnePoint p;
  ContactMemory memory;
  memory.reset(1, 1);
  const double dt = 1e-3;
  const Vec3s x = {Vec3(0, 1e-3, 0)};
  Vec3s v = {Vec3(3.0, -2.0, 0)};
  ContactSettings projection;
  projection.is_forecasting = false;
  respond_to_obstacles(p.system, p.obstacles, {projection}, x, dt, dt, {}, memory, v);
  EXPECT_NEAR(x[0].y() + dt * v[0].y(), 3e-4, 1e-15);
  const double dv_n = (3e-4 + 1e-3) / dt;  // 1.3 m/s, less than the approach
  EXPECT_NEAR(v[0].x(), 3.0 - 0.5 * dv_n, 1e-12);
  EXPECT_EQ(memory.push[0], Vec3::Zero());
}

TEST(ObstacleContact, PushBeyondTheApproachIsNotKeptAsVelocity) {
  // Resting 0.1 mm inside the band's lower half and barely approaching: the move to the target is mostly
  // position correction, handed back as `push` so the step can remove it after the position update.
  OnePoint p;
  ContactMemory memory;
  memory.reset(1, 1);
  const double dt = 1e-3;
  const Vec3s x = {Vec3(0, 3.5e-4, 0)};
  Vec3s v = {Vec3(0, -0.01, 0)};
  respond_to_obstacles(p.system, p.obstacles, {ContactSettings{}}, x, dt, dt, {}, memory, v);
  const double dv_n = (forecast_distance(3.4e-4, 3e-4, 6e-4) - 3.4e-4) / dt;
  EXPECT_NEAR(v[0].y(), -0.01 + dv_n, 1e-12);
  EXPECT_NEAR(memory.push[0].y(), dv_n - 0.01, 1e-12);  // all but the 0.01 m/s that ended the approach
}

TEST(ObstacleContact, SticksWhenFrictionCanStopTheSliding) {
  OnePoint p;
  ContactMemory memory;
  memory.reset(1, 1);
  const Vec3s x = {Vec3(0, 4e-4, 0)};
  Vec3s v = {Vec3(0.4, -1.0, 0)};  // mu * 1 m/s = 0.5 m/s > 0.4 m/s: sticks
  respond_to_obstacles(p.system, p.obstacles, {ContactSettings{}}, x, 1e-3, 1e-3, {}, memory, v);
  EXPECT_EQ(v[0].x(), 0.0);
}

TEST(ObstacleContact, RepeatedPassesDoNotPushFurther) {
  // Passes alternate with strain limiting: a second pass on an unchanged velocity is a no-op.
  OnePoint p;
  ContactMemory memory;
  memory.reset(1, 1);
  const Vec3s x = {Vec3(0, 4e-4, 0)};
  Vec3s v = {Vec3(0.1, -0.5, 0)};
  respond_to_obstacles(p.system, p.obstacles, {ContactSettings{}}, x, 1e-3, 1e-3, {}, memory, v);
  const Vec3 once = v[0];
  respond_to_obstacles(p.system, p.obstacles, {ContactSettings{}}, x, 1e-3, 1e-3, {}, memory, v);
  EXPECT_NEAR((v[0] - once).norm(), 0.0, 1e-12);  // round-off of re-evaluating phi at the target
}

TEST(ObstacleContact, PinnedAndFarVerticesAreLeftAlone) {
  OnePoint p;
  ContactMemory memory;
  memory.reset(1, 1);
  const Vec3s far = {Vec3(0, 1.0, 0)};
  Vec3s v = {Vec3(0.3, -0.1, 0)};
  respond_to_obstacles(p.system, p.obstacles, {ContactSettings{}}, far, 1e-3, 1e-3, {}, memory, v);
  EXPECT_EQ(v[0], Vec3(0.3, -0.1, 0));
  p.system.is_pinned = {1};
  const Vec3s inside = {Vec3(0, -0.1, 0)};
  respond_to_obstacles(p.system, p.obstacles, {ContactSettings{}}, inside, 1e-3, 1e-3, {}, memory, v);
  EXPECT_EQ(v[0], Vec3(0.3, -0.1, 0));
}

}  // namespace
}  // namespace weft::response
