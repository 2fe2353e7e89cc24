// Adaptive dt control: strain that no dt cures is taken non-strictly, whatever the pattern of rejections.
#include "weft/sim/stepper.hpp"

#include <gtest/gtest.h>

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
