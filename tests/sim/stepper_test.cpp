// Adaptive dt control: strain that no dt cures is taken non-strictly, whatever the pattern of rejections.
#include "weft/sim/stepper.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "weft/core/error.hpp"
#include "weft/scene/load.hpp"
#include "weft/sim/world.hpp"

namespace weft::sim {
namespace {

// A 1 m sheet (8 x 8) pulled by its four corners to 1.5 times its size over 1 s, `end` frames at 24 fps.
scene::Scene pulled_sheet(int end) {
  const std::string text = R"({
    "frames": {"end": )" + std::to_string(end) +
                           R"(, "fps": 24},
    "cloths": [{"name": "sheet", "mesh": {"grid": {"size": [1, 1], "resolution": [8, 8]}},
                "transform": {"translate": [0, 1, 0]}, "material": {"preset": "cotton"},
                "pins": [{"vertices": [0], "motion": [{"time": 0}, {"time": 1, "translate": [-0.25, 0, -0.25]}]},
                         {"vertices": [7], "motion": [{"time": 0}, {"time": 1, "translate": [0.25, 0, -0.25]}]},
                         {"vertices": [56], "motion": [{"time": 0}, {"time": 1, "translate": [-0.25, 0, 0.25]}]},
                         {"vertices": [63], "motion": [{"time": 0}, {"time": 1, "translate": [0.25, 0, 0.25]}]}]}]})";
  return scene::load_scene_text(text, "stretched.json", ".");
}

TEST(Stepper, StrainThatHalvingDoesNotCureGoesNonStrictEvenBetweenAcceptedSteps) {
  // A 1 m sheet (8 x 8) pulled by its four corners to 1.5 times its size over 1 s: past 1.1 times no dt keeps the
  // edges within the strain limit. Here steps at the halved dt are accepted in between (strain just within 1.01
  // times the limit), so rejections never come three in a row; counting only those halved dt to dt_min by frame 6
  // (exit 1). The frame must instead go on non-strictly at a quarter of the dt that first failed.
  const scene::Scene s = pulled_sheet(12);
  World world(s);
  Stepper stepper(world);
  int non_strict = 0;
  for (int f = 2; f <= 12; ++f) {
    AdvanceReport a;
    ASSERT_NO_THROW(a = stepper.advance_to(s.frames.time_of(f), f)) << "frame " << f;
    non_strict += a.strain_exceeded_steps;
    // The fallback keeps dt near the stable step (2 ms: 21 per frame); the collapse took tens of thousands.
    EXPECT_LT(a.substeps, 200) << "frame " << f;
    EXPECT_GE(a.dt_smallest, 1e-5) << "frame " << f;
  }
  EXPECT_GT(non_strict, 0);
}

TEST(Stepper, AStepRejectedForStrainSaysSoByItsStage) {
  // The sheet of the test above, stepped strictly at the stable dt: once the corners have pulled it past what the
  // strain limit allows, a step is rejected by the strain limit, the stage the stepper retries non-strictly.
  const scene::Scene s = pulled_sheet(24);
  World world(s);
  const double dt = world.stable_dt();
  StepReport r;
  while (world.state().t < 1.0) {
    r = world.step(world.state().t + dt);
    if (!r.is_accepted) break;
  }
  ASSERT_FALSE(r.is_accepted) << "the sheet was never stretched past the limit";
  EXPECT_EQ(r.failed_stage, FailedStage::kStrainLimit) << stage_name(r.failed_stage) << ": " << r.detail;
}

// A 1 m sheet of 0.125 m edges (half edge 62.5 mm) at 1 m height, with or without a 0.2 m ball below it, moving at
// `v` (m/s) everywhere, or spinning about y at `spin` (rad/s).
double travel_bound(bool has_ball, const Vec3& v, double spin = 0.0, bool self_collision = false) {
  const std::string text = R"({"frames": {"end": 2, "fps": 24}, "solver": {"self_collision": )" +
                           std::string(self_collision ? "true" : "false") + R"(},
    "cloths": [{"name": "sheet", "mesh": {"grid": {"size": [1, 1], "resolution": [9, 9]}},
                "transform": {"translate": [0, 1, 0]}, "material": {"preset": "cotton"}}])" +
                           std::string(has_ball ? R"(, "obstacles": [{"name": "ball", "shape": {"sphere": {"radius":
                           0.2}}, "transform": {"translate": [0, 0.5, 0]}}])"
                                                : "") +
                           "}";
  World world(scene::load_scene_text(text, "travel.json", "."));
  State s = world.state();
  for (size_t i = 0; i < s.v.size(); ++i) s.v[i] = v + spin * Vec3::UnitY().cross(s.x[i] - Vec3(0, 1, 0));
  world.restore(s, {}, world.stage_state());
  world.prepare(0.0, world.solver().dt_max);
  return world.travel_dt_bound();
}

TEST(Stepper, TravelIsBoundedByDeformationAndNearObstaclesOnly) {
  const double dt_max = 1.0 / 240.0;  // the default solver.dt_max
  // A rigid fall far from any obstacle: not bounded, however fast (half an edge at 20 m/s would be 3.1 ms).
  EXPECT_DOUBLE_EQ(travel_bound(false, Vec3(0, -20, 0)), dt_max);
  // 0.3 m above the ball's top (0.7 m), the band about 1 mm: at 20 m/s for at most 0.3 m it may fall freely; at
  // 200 m/s it would reach the band within 1.5 ms, so the nearest vertex moves at most half an edge a step.
  EXPECT_DOUBLE_EQ(travel_bound(true, Vec3(0, -20, 0)), dt_max);
  EXPECT_NEAR(travel_bound(true, Vec3(0, -200, 0)), 0.3 / 200.0, 0.01 * 0.3 / 200.0);
  // Spinning at 20 rad/s: an edge's ends move around each other at 20 rad/s times its length (both edges and
  // diagonals): half its length a step is 25 ms, over dt_max. At 400 rad/s, 1.25 ms.
  EXPECT_DOUBLE_EQ(travel_bound(false, Vec3::Zero(), 20.0), dt_max);
  EXPECT_NEAR(travel_bound(false, Vec3::Zero(), 400.0), 0.5 / 400.0, 1e-12);
  // With self-collision a vertex also moves at most half an edge relative to the cloth's mean motion: the corners
  // (0.707 m out) at 20 rad/s, 4.4 ms, over dt_max; at 400 rad/s 0.22 ms. A rigid fall is still free.
  EXPECT_DOUBLE_EQ(travel_bound(false, Vec3(0, -20, 0), 0.0, true), dt_max);
  EXPECT_DOUBLE_EQ(travel_bound(false, Vec3::Zero(), 20.0, true), dt_max);
  EXPECT_NEAR(travel_bound(false, Vec3::Zero(), 400.0, true), 0.0625 / (400.0 * std::sqrt(0.5)), 1e-9);
}

TEST(Stepper, FailedStagesHaveTheirNamesOfMessages) {
  EXPECT_STREQ(stage_name(FailedStage::kNone), "");
  EXPECT_STREQ(stage_name(FailedStage::kSelfCollision), "self collision");
  EXPECT_STREQ(stage_name(FailedStage::kObstacleContact), "obstacle contact");
  EXPECT_STREQ(stage_name(FailedStage::kNan), "nan");
  EXPECT_STREQ(stage_name(FailedStage::kIntegrate), "integrate");
  EXPECT_STREQ(stage_name(FailedStage::kStrainLimit), "strain limit");
}

}  // namespace
}  // namespace weft::sim
