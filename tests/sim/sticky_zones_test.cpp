// Sticky zones: points follow their targets on a moving body, break when pulled past their distance and stay
// broken, do nothing outside their window; pins ride on obstacles.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "weft/character/skinned_mesh.hpp"
#include "weft/obstacle/surface_binding.hpp"
#include "weft/response/strain_limit.hpp"
#include "weft/scene/load.hpp"
#include "weft/scene/mesh_topology.hpp"
#include "weft/sim/stepper.hpp"
#include "weft/sim/world.hpp"

namespace weft::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Keys of a horizontal circle of radius r (m) about the start, one turn in `period` s, as 16 linear segments.
std::string circle_keys(double r, double period) {
  std::string keys;
  for (int k = 0; k <= 16; ++k) {
    const double a = 2.0 * kPi * k / 16.0;
    keys += std::string(k ? ", " : "") + "{\"time\": " + std::to_string(period * k / 16.0) + ", \"translate\": [" +
            std::to_string(r * std::sin(a)) + ", 0, " + std::to_string(r * (1.0 - std::cos(a))) + "]}";
  }
  return "[" + keys + "]";
}

// A 0.3 m sheet lying on a 0.1 m ball whose centre patch (3 x 3 vertices) sticks to the ball; the ball circles.
scene::Scene ball_scene(const std::string& zone) {
  return scene::load_scene_text(R"({
    "frames": {"end": 36, "fps": 24},
    "cloths": [{"name": "sheet", "mesh": {"grid": {"size": [0.3, 0.3], "resolution": [11, 11]}},
                "transform": {"translate": [0, 1.1015, 0]}, "material": {"preset": "cotton"}}],
    "obstacles": [{"name": "ball", "shape": {"sphere": {"radius": 0.1}}, "transform": {"translate": [0, 1, 0]},
                   "motion": )" + circle_keys(0.2, 1.5) +
                                    R"(}],
    "sticky_zones": [)" + zone + R"(]})",
                                "sticky.json", ".");
}

const std::string kCentreZone = R"({"name": "top", "cloth": "sheet",
    "vertices": {"box": {"min": [-0.031, 0, -0.031], "max": [0.031, 2, 0.031]}},
    "target": {"obstacle": "ball"}, "stiffness": 200, "damping": 1})";

TEST(StickyZones, PointsOnACirclingBallStayAtTheirBindingsAndTheRestSwings) {
  const scene::Scene s = ball_scene(kCentreZone);
  World world(s);
  Stepper stepper(world);
  const response::StickyZones& zones = world.sticky_zones();
  ASSERT_EQ(zones.vertices(0).size(), 9u);
  const int corner = 0;  // a free corner, 0.21 m from the patch
  double worst = 0.0, corner_lo = 1e9, corner_hi = -1e9, travel = 0.0;
  const Vec3 middle0 = world.state().x[zones.vertices(0)[4]];
  for (int f = 2; f <= s.frames.end; ++f) {
    stepper.advance_to(s.frames.time_of(f), f);
    const double t = s.frames.time_of(f);
    const Vec3s target = zones.targets(world.obstacles(), 0, t);
    for (size_t i = 0; i < target.size(); ++i)
      worst = std::max(worst, (world.state().x[zones.vertices(0)[i]] - target[i]).norm());
    // The corner relative to the ball's centre (found from the patch's middle target, 0.1015 m above it).
    const Vec3 centre = target[4] - Vec3(0, 0.1015, 0);
    const double along = (world.state().x[corner] - centre).x();
    corner_lo = std::min(corner_lo, along);
    corner_hi = std::max(corner_hi, along);
    travel = std::max(travel, (world.state().x[zones.vertices(0)[4]] - middle0).norm());
  }
  std::printf("worst %.3g m, corner range %.3g m, travel %.3g m\n", worst, corner_hi - corner_lo, travel);
  // The pull per unit mass is 200 N/m over the patch's 1.5 g: the weight and the swing of the 13 g sheet hung on it
  // (~0.2 N) stretch the springs ~1 mm; 3 mm allows the swing's peaks.
  EXPECT_LT(worst, 3e-3);
  // The patch went round the 0.2 m circle with the ball: across its 0.4 m diameter (1 mm short at most).
  EXPECT_GT(travel, 0.39);
  // The free corner is not carried rigidly: it drapes and swings relative to the ball by centimetres.
  EXPECT_GT(corner_hi - corner_lo, 0.02);
  EXPECT_EQ(zones.broken(), 0);
}

TEST(Pins, RideOnAnObstacleExactly) {
  const scene::Scene s = scene::load_scene_text(R"({
    "frames": {"end": 19, "fps": 24},
    "cloths": [{"name": "sheet", "mesh": {"grid": {"size": [0.3, 0.3], "resolution": [11, 11]}},
                "transform": {"translate": [0, 1.1015, 0]}, "material": {"preset": "cotton"},
                "pins": [{"vertices": [60], "target": {"obstacle": "ball"}}]}],
    "obstacles": [{"name": "ball", "shape": {"sphere": {"radius": 0.1}}, "transform": {"translate": [0, 1, 0]},
                   "motion": )" + circle_keys(0.2, 1.5) +
                                                    R"(}]})",
                                                "pin.json", ".");
  World world(s);
  Stepper stepper(world);
  const Vec3 start = world.state().x[60];
  // Frames 10 and 19 (t = 0.375 and 0.75 s) fall on keys 4 and 8 of the circle: offsets (0.2, 0, 0.2), (0, 0, 0.4).
  stepper.advance_to(s.frames.time_of(10), 10);
  EXPECT_LT((world.state().x[60] - (start + Vec3(0.2, 0, 0.2))).norm(), 1e-12);  // round-off of the key values
  stepper.advance_to(s.frames.time_of(19), 19);
  EXPECT_LT((world.state().x[60] - (start + Vec3(0, 0, 0.4))).norm(), 1e-12);
}

// A sheet whose centre patch sticks to the world; its two near corners are yanked 0.3 m sideways in 0.1 s and
// brought back by t = 0.9 s.
scene::Scene yank_scene(const std::string& frames) {
  const std::string yank = R"([{"time": 0.05, "translate": [0, 0, 0]}, {"time": 0.15, "translate": [0.3, 0, 0]},
                               {"time": 0.5, "translate": [0.3, 0, 0]}, {"time": 0.9, "translate": [0, 0, 0]}])";
  return scene::load_scene_text(R"({
    "frames": {"end": 24, "fps": 24},
    "cloths": [{"name": "sheet", "mesh": {"grid": {"size": [0.3, 0.3], "resolution": [11, 11]}},
                "transform": {"translate": [0, 1, 0]}, "material": {"preset": "cotton"},
                "pins": [{"vertices": [0], "motion": )" +
                                    yank + R"(}, {"vertices": [10], "motion": )" + yank + R"(}]}],
    "sticky_zones": [{"name": "held", "cloth": "sheet", "frames": )" +
                                    frames + R"(,
                      "vertices": {"box": {"min": [-0.031, 0, -0.031], "max": [0.031, 2, 0.031]}},
                      "target": {"world": true}, "stiffness": 20, "damping": 0.1, "break_distance": 0.02}]})",
                                "yank.json", ".");
}

TEST(StickyZones, BreakAtTheirDistanceWithinOneStepAndNeverReattach) {
  const scene::Scene s = yank_scene("[1, 24]");
  World world(s);
  const response::StickyZones& zones = world.sticky_zones();
  const std::vector<int>& v = zones.vertices(0);
  const double dt = 1.0 / 960.0;
  std::vector<char> was_broken(v.size(), 0);
  int first_break_step = -1;
  for (int k = 1; k * dt <= s.frames.time_of(s.frames.end) + 1e-12; ++k) {
    const Vec3s x0 = world.state().x;
    ASSERT_TRUE(world.step(k * dt, false).is_accepted) << "step " << k;
    const Vec3s target = zones.targets(world.obstacles(), 0, k * dt);
    const std::vector<char>& is_broken = zones.broken_points(0);
    for (size_t i = 0; i < v.size(); ++i) {
      ASSERT_FALSE(was_broken[i] && !is_broken[i]) << "point " << i << " re-attached at step " << k;
      const double d = (world.state().x[v[i]] - target[i]).norm();
      // Held, a point is never farther than the break distance at a step's end; the step it lets go, it is past it
      // by no more than it moved in that step (the world target does not move).
      if (!is_broken[i]) {
        EXPECT_LE(d, 0.02) << "point " << i << ", step " << k;
      } else if (!was_broken[i]) {
        EXPECT_GT(d, 0.02) << "point " << i << ", step " << k;
        EXPECT_LE(d, 0.02 + (world.state().x[v[i]] - x0[v[i]]).norm() + 1e-12) << "point " << i << ", step " << k;
        if (first_break_step < 0) first_break_step = k;
      }
      was_broken[i] = is_broken[i];
    }
  }
  EXPECT_EQ(zones.broken(), 9);  // the whole patch let go, and stayed so while the corners came back
  EXPECT_EQ(zones.held(s.frames.time_of(s.frames.end)), 0);
  // It held through the start of the yank (at 0.05 s) and let go during it (by 0.15 s).
  EXPECT_GT(first_break_step * dt, 0.05);
  EXPECT_LT(first_break_step * dt, 0.15);
}

TEST(StickyZones, StayStableAtAnyStiffness) {
  // 10^7 N/m on a 1.5 g patch (omega = 8e4 rad/s, 300 times past what an explicit 4 ms step could take) holding
  // a sheet that falls around it and swings.
  const scene::Scene s = scene::load_scene_text(R"({"frames": {"end": 24, "fps": 24},
    "cloths": [{"name": "sheet", "mesh": {"grid": {"size": [0.3, 0.3], "resolution": [11, 11]}},
                "transform": {"translate": [0, 1, 0]}, "material": {"preset": "cotton"}}],
    "sticky_zones": [{"name": "held", "cloth": "sheet",
                      "vertices": {"box": {"min": [-0.031, 0, -0.031], "max": [0.031, 2, 0.031]}},
                      "target": {"world": true}, "stiffness": 1e7, "damping": 1e3}]})",
                                                "stiff.json", ".");
  World world(s);
  Stepper stepper(world);
  for (int f = 2; f <= s.frames.end; ++f) {
    stepper.advance_to(s.frames.time_of(f), f);
    for (const Vec3& x : world.state().x) ASSERT_TRUE(x.allFinite()) << "frame " << f;
  }
  // The sheet's weight (0.13 N) stretches the springs by 1e-8 m; 1e-6 m allows what strain limiting moves.
  const Vec3s target = world.sticky_zones().targets(world.obstacles(), 0, s.frames.time_of(s.frames.end));
  for (size_t i = 0; i < target.size(); ++i)
    EXPECT_LT((world.state().x[world.sticky_zones().vertices(0)[i]] - target[i]).norm(), 1e-6);
  EXPECT_LE(response::max_edge_strain(world.system(), world.state().x), s.solver.strain_limit * 1.01);
}

// Positions at every frame end.
std::vector<Vec3s> frame_positions(const scene::Scene& s) {
  World world(s);
  Stepper stepper(world);
  std::vector<Vec3s> out{world.state().x};
  for (int f = s.frames.start + 1; f <= s.frames.end; ++f) {
    stepper.advance_to(s.frames.time_of(f), f);
    out.push_back(world.state().x);
  }
  return out;
}

TEST(StickyZones, DoNothingOutsideTheirWindow) {
  const std::string zone = R"({"name": "top", "cloth": "sheet",
      "vertices": {"box": {"min": [-0.031, 0, -0.031], "max": [0.031, 2, 0.031]}},
      "target": {"obstacle": "ball"}, "stiffness": 200, "damping": 1, "frames": )";
  const std::vector<Vec3s> plain = frame_positions(ball_scene(""));
  const std::vector<Vec3s> late = frame_positions(ball_scene(zone + "[40, 48]}"));
  const std::vector<Vec3s> middle = frame_positions(ball_scene(zone + "[12, 20]}"));
  // Bit for bit: a zone changes nothing before its window opens (frame index k is frame k + 1).
  for (size_t k = 0; k < plain.size(); ++k) EXPECT_TRUE(late[k] == plain[k]) << "frame " << k + 1;
  for (size_t k = 0; k < 12; ++k) EXPECT_TRUE(middle[k] == plain[k]) << "frame " << k + 1;
  // ...and does hold the patch once it is open (the guard above would pass for a zone that never acts).
  double apart = 0.0;
  for (size_t k = 12; k < plain.size(); ++k)
    for (size_t i = 0; i < plain[k].size(); ++i) apart = std::max(apart, (middle[k][i] - plain[k][i]).norm());
  EXPECT_GT(apart, 0.01);
}

// The character's world vertex positions at time t, straight from its skin (scene/scene.hpp's placement rule).
Vec3s skinned(const scene::Obstacle& body, double t) {
  Vec3s x;
  body.shape.skin->positions(t, x);
  scene::append_cap_vertices(body.shape.cap_loops, x);
  for (Vec3& p : x) p = body.placement.apply(body.shape.scale * p);
  return x;
}

std::string character_scene(const Vec3& patch_at) {
  return R"({"frames": {"end": 9, "fps": 24},
    "cloths": [{"name": "patch", "mesh": {"grid": {"size": [0.04, 0.04], "resolution": [5, 5]}},
                "transform": {"translate": [)" +
         std::to_string(patch_at.x()) + ", " + std::to_string(patch_at.y()) + ", " + std::to_string(patch_at.z()) +
         R"(]}, "material": {"preset": "cotton"},
                "pins": [{"vertices": [0], "target": {"obstacle": "body"}}]}],
    "obstacles": [{"name": "body", "transform": {"translate": [0, 1.03, 0]},
                   "shape": {"mesh": {"file": ")" +
         std::string(WEFT_SOURCE_DIR) + R"(/assets/characters/BCN_Epileptic.X",
                                      "animation": {"name": "Epileptisch", "speed": 0.5},
                                      "sdf": {"voxel_size": 0.005, "cap_holes": true}}}}],
    "sticky_zones": [{"name": "cap", "cloth": "patch", "vertices": {"box": {"min": [-9, -9, -9], "max": [9, 9, 9]}},
                      "target": {"obstacle": "body"}, "stiffness": 20, "damping": 0.05}]})";
}

TEST(StickyZones, FollowASkinnedCharactersSurfaceAtEveryKeyframe) {
  // A 4 cm patch laid 3 mm above the top of the head (found from the skin at t = 0) sticks to the head; its
  // corner vertex 0 is pinned to the head instead (the zone leaves it to the pin).
  const scene::Scene probe = scene::load_scene_text(character_scene(Vec3(0, 3, 0)), "probe.json", ".");
  const scene::Obstacle& body = probe.obstacles[0];
  Vec3 top(0, -1e9, 0);
  for (const Vec3& p : skinned(body, 0.0))
    if (p.y() > top.y()) top = p;
  const scene::Scene s = scene::load_scene_text(character_scene(top + Vec3(0, 0.003, 0)), "head.json", ".");
  World world(s);
  Stepper stepper(world);
  // The expected path: each point bound to the skin's own mesh at t = 0 and carried by it.
  const std::vector<obstacle::Binding> bound =
      obstacle::bind_to_mesh(s.obstacles[0].shape.triangles, skinned(s.obstacles[0], 0.0), world.state().x);
  double worst = 0.0, moved = 0.0;
  for (int f = 2; f <= s.frames.end; ++f) {
    stepper.advance_to(s.frames.time_of(f), f);
    const Vec3s expected = obstacle::mesh_bound_points(s.obstacles[0].shape.triangles,
                                                       skinned(s.obstacles[0], s.frames.time_of(f)), bound);
    // Vertex 0 is pinned to the body: on its surface point to round-off (the pin lands there every step).
    EXPECT_LT((world.state().x[0] - expected[0]).norm(), 1e-9) << "frame " << f;
    for (size_t i = 1; i < expected.size(); ++i) {
      worst = std::max(worst, (world.state().x[i] - expected[i]).norm());
      moved = std::max(moved, (expected[i] - s.cloths[0].positions[i]).norm());
    }
  }
  std::printf("worst %.3g m, head moved %.3g m\n", worst, moved);
  EXPECT_LT(worst, 0.005);  // the SDF's voxel size
  EXPECT_GT(moved, 0.01);   // the head did move: the check is not of a body at rest
}

}  // namespace
}  // namespace weft::sim
