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

// One free vertex (as OnePoint) over a plate 1 mm thick, centred at y = 0, much thinner than one step's travel.
struct OverAPlate {
  OnePoint p;
  ContactMemory memory;
  static constexpr double kHalf = 5e-4;  // m, half the plate's thickness
  OverAPlate() {
    scene::Shape plate;
    plate.kind = scene::Shape::Kind::kBox;
    plate.size = Vec3(1.0, 2.0 * kHalf, 1.0);
    p.obstacles[0] = std::make_unique<obstacle::AnalyticObstacle>("plate", plate, obstacle::RigidMotion());
    memory.reset(1, 1);
  }
  // The vertex at height y0 moving at velocity v for dt = 2 ms; returns the velocity after contact.
  Vec3 respond(double y0, const Vec3& v0) {
    const Vec3s x = {Vec3(0, y0, 0)};
    Vec3s v = {v0};
    respond_to_obstacles(p.system, p.obstacles, {ContactSettings{}}, x, 2e-3, 2e-3, {}, memory, v);
    return v[0];
  }
};

TEST(ObstacleContact, StopsAVertexWhosePathGoesThroughAThinPlate) {
  // From 5 mm above the plate's top face at 3 m/s down: the step's 6 mm of travel ends on the far side, 1 mm below
  // the plate (phi 0.5 mm there, within the band of the bottom face), or 3.5 mm below it (phi 3 mm, no contact at
  // the end point at all), or inside it past the middle (nearest face: the bottom). In each case the approach ends
  // at the top face (inelastic): no normal velocity is left, and the end point is above the plate by the thickness.
  for (const double travel : {6.5e-3, 9e-3, 5.7e-3}) {
    OverAPlate plate;
    const double y0 = OverAPlate::kHalf + 5e-3;
    const Vec3 v = plate.respond(y0, Vec3(0.2, -travel / 2e-3, 0));
    EXPECT_NEAR(v.y(), 0.0, 1e-12) << "travel " << travel;  // stopped, not pushed: 5 mm above its target
    EXPECT_GE(y0 + 2e-3 * v.y(), OverAPlate::kHalf + 3e-4) << "travel " << travel;
    EXPECT_LT(v.x(), 0.2) << "travel " << travel;  // friction of the stopped approach
    EXPECT_EQ(plate.memory.normal[0], Vec3::UnitY()) << "travel " << travel;
    EXPECT_EQ(unresolved_contacts(plate.memory), 0) << "travel " << travel;
  }
}

TEST(ObstacleContact, PathsThatDoNotReachAThinPlateAreLeftAlone) {
  // Sliding 0.1 mm above the band (top face + 0.7 mm) fast along the plate, and falling to just above the band:
  // the path never comes within the band, so nothing changes (the sphere tracing runs and finds no entry).
  OverAPlate plate;
  EXPECT_EQ(plate.respond(OverAPlate::kHalf + 7e-4, Vec3(3.0, 0, 0)), Vec3(3.0, 0, 0));
  EXPECT_EQ(plate.respond(OverAPlate::kHalf + 5e-3, Vec3(0, -2.0, 1.0)), Vec3(0, -2.0, 1.0));  // ends 1 mm above
  // Leaving the band upward from rest on the plate: the end point decides, and it is out of the band.
  EXPECT_EQ(plate.respond(OverAPlate::kHalf + 4e-4, Vec3(0, 1.0, 0)), Vec3(0, 1.0, 0));
  EXPECT_EQ(plate.memory.push[0], Vec3::Zero());
}

TEST(ObstacleContact, PathsPastAThinPlatesRimAreLeftAlone) {
  // Falling 0.3 mm beside the plate's rim (x half-size 0.5 m): the path passes within the band of the rim but never
  // through the plate, so the end point, 2 mm below the rim's lower corner and out of the band, decides: no contact.
  OverAPlate plate;
  const Vec3s x = {Vec3(0.5 + 3e-4, OverAPlate::kHalf + 5e-3, 0)};
  Vec3s v = {Vec3(0, -4.0, 0)};  // 8 mm in the 2 ms step: ends 2.5 mm below the plate's middle
  respond_to_obstacles(plate.p.system, plate.p.obstacles, {ContactSettings{}}, x, 2e-3, 2e-3, {}, plate.memory, v);
  EXPECT_EQ(v[0], Vec3(0, -4.0, 0));
  EXPECT_EQ(plate.memory.normal[0], Vec3::Zero());
}

}  // namespace
}  // namespace weft::response
