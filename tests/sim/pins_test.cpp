// Pins hold their vertices exactly on the pin's keyframed pose at every frame.
#include <gtest/gtest.h>

#include "weft/scene/load.hpp"
#include "weft/sim/stepper.hpp"
#include "weft/sim/world.hpp"

namespace weft::sim {
namespace {

TEST(Pins, FollowTheirKeyframesExactly) {
  // A 0.4 m sheet whose corner 0 is lifted 0.15 m and turned 90 degrees about y (about the pin's rest
  // centroid, the vertex itself: so it only translates) over 0.5 s, while the middle of the far edge,
  // 0.45 m away, stays fixed (the lift stretches their distance by 5.5%, within the strain limit).
  const scene::Scene s = scene::load_scene_text(R"({
    "frames": {"end": 25, "fps": 24},
    "cloths": [{"name": "sheet", "mesh": {"grid": {"size": [0.4, 0.4], "resolution": [5, 5]}},
                "transform": {"translate": [0, 1, 0]}, "material": {"preset": "cotton"},
                "pins": [{"vertices": [0], "motion": [{"time": 0, "translate": [0, 0, 0]},
                                                       {"time": 0.5, "translate": [0, 0.15, 0], "rotate": [0, 90, 0]}]},
                         {"vertices": [22]}]}]})",
                                                "pins.json", ".");
  World world(s);
  Stepper stepper(world);
  const Vec3 start0 = world.state().x[0], start4 = world.state().x[22];
  for (int f = 2; f <= 25; ++f) {
    stepper.advance_to(s.frames.time_of(f), f);
    const double t = s.frames.time_of(f), u = std::min(t / 0.5, 1.0);
    // Positions are set from the pin's pose each step: equal to round-off of the interpolation (1e-15 m).
    EXPECT_NEAR((world.state().x[0] - (start0 + Vec3(0, 0.15 * u, 0))).norm(), 0.0, 1e-12) << "frame " << f;
    EXPECT_NEAR((world.state().x[22] - start4).norm(), 0.0, 1e-12) << "frame " << f;
  }
  // The free corner next to the lifted one was dragged up with it, against gravity.
  EXPECT_GT(world.state().x[1].y(), start0.y());
}

}  // namespace
}  // namespace weft::sim
