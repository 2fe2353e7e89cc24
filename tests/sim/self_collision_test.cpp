// Cloth-cloth contact in the step: stacked sheets dropped on a sphere end every frame without intersecting
// triangle pairs (the exact audit), and the same scene without self-collision does intersect.
#include <gtest/gtest.h>

#include <string>

#include "weft/scene/load.hpp"
#include "weft/sim/frame_quality.hpp"
#include "weft/sim/stepper.hpp"
#include "weft/sim/world.hpp"

namespace weft::sim {
namespace {

// Two 0.6 m cotton sheets (12 x 12), 2 cm apart, falling onto a 0.2 m sphere for 10 frames.
scene::Scene stacked(bool self_collision) {
  std::string sheets;
  for (int k = 0; k < 2; ++k)
    sheets += std::string(k ? "," : "") + R"({"name": "s)" + std::to_string(k) +
              R"(", "mesh": {"grid": {"size": [0.6, 0.6], "resolution": [12, 12]}},
                 "transform": {"translate": [)" +
              std::to_string(0.01 * k) + ", " + std::to_string(0.25 + 0.02 * k) + R"(, 0]},
                 "material": {"preset": "cotton"}})";
  return scene::load_scene_text(R"({"frames": {"end": 11}, "solver": {"self_collision": )" +
                                    std::string(self_collision ? "true" : "false") + R"(},
    "cloths": [)" + sheets + R"(],
    "obstacles": [{"name": "ball", "shape": {"sphere": {"radius": 0.2}}}]})",
                                "stacked.json", ".");
}

TEST(SelfCollision, StackedSheetsOnASphereNeverIntersect) {
  const scene::Scene s = stacked(true);
  World world(s);
  Stepper stepper(world);
  ASSERT_TRUE(world.self_contact().has_value());
  for (int f = 2; f <= s.frames.end; ++f) {
    stepper.advance_to(s.frames.time_of(f), f);
    const FrameQuality q = measure_frame(world);
    EXPECT_EQ(q.self_intersections, 0) << "frame " << f;  // exact: no tolerance
    EXPECT_EQ(q.penetrating_vertices, 0) << "frame " << f;
  }
}

TEST(SelfCollision, WithoutItTheSameSheetsPassThroughEachOther) {
  // The control: the audit sees the crossing when nothing prevents it (so the test above can fail).
  const scene::Scene s = stacked(false);
  World world(s);
  Stepper stepper(world);
  for (int f = 2; f <= s.frames.end; ++f) stepper.advance_to(s.frames.time_of(f), f);
  const failsafe::SelfContact audit(world.system());
  EXPECT_GT(audit.intersections(world.state().x), 0);
}

}  // namespace
}  // namespace weft::sim
