// Sticky zones and obstacle targets as read from a scene: selections by index, box and UV box, and the errors a
// zone can have, each at its JSON pointer.
#include <gtest/gtest.h>

#include "weft/core/error.hpp"
#include "weft/scene/load.hpp"

namespace weft::scene {
namespace {

// A 5 x 5 grid sheet (0.4 m, vertex i + 5 j at x = -0.2 + 0.1 i, z = -0.2 + 0.1 j, uv (i/4, j/4)), a ball, and
// the zone or pins given.
std::string scene_with(const std::string& zones, const std::string& pins = "[]") {
  return R"({"frames": {"end": 10},
  "cloths": [{"name": "sheet", "mesh": {"grid": {"size": [0.4, 0.4], "resolution": [5, 5]}},
              "material": {"preset": "cotton"}, "pins": )" +
         pins + R"(}],
  "obstacles": [{"name": "ball", "shape": {"sphere": {"radius": 0.1}}}],
  "sticky_zones": )" +
         zones + "}";
}

std::string input_error(const std::string& text) {
  try {
    load_scene_text(text, "z.json", ".");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

TEST(StickyZoneScene, SelectsByIndicesBoxAndUvBox) {
  const Scene s = load_scene_text(scene_with(R"([
    {"name": "a", "cloth": "sheet", "vertices": {"indices": [3, 1, 3]}, "target": {"world": true}, "stiffness": 5},
    {"name": "b", "cloth": "sheet", "vertices": {"box": {"min": [-0.25, -1, 0.15], "max": [0.25, 1, 0.25]}},
     "target": {"obstacle": "ball"}, "frames": [2, 8], "fade_frames": 3, "stiffness": 5, "damping": 0.1,
     "break_distance": 0.02},
    {"name": "c", "cloth": "sheet", "vertices": {"uv_box": {"min": [0, 0], "max": [0.3, 0.3]}},
     "target": {"world": true}, "stiffness": 5}])"),
                                  "z.json", ".");
  ASSERT_EQ(s.sticky_zones.size(), 3u);
  EXPECT_EQ(s.sticky_zones[0].vertices, (std::vector<int>{1, 3}));
  EXPECT_EQ(s.sticky_zones[0].target.obstacle_index, -1);
  EXPECT_EQ(s.sticky_zones[0].first_frame, 1);  // the whole shot by default
  EXPECT_EQ(s.sticky_zones[0].last_frame, 10);
  EXPECT_EQ(s.sticky_zones[1].vertices, (std::vector<int>{20, 21, 22, 23, 24}));  // the row z = 0.2
  EXPECT_EQ(s.sticky_zones[1].target.obstacle_index, 0);
  EXPECT_EQ(s.sticky_zones[1].fade_frames, 3);
  EXPECT_EQ(s.sticky_zones[1].break_distance, 0.02);
  EXPECT_EQ(s.sticky_zones[2].vertices, (std::vector<int>{0, 1, 5, 6}));  // u, v in {0, 0.25}
}

TEST(StickyZoneScene, PinsRideOnNamedObstacles) {
  const Scene s =
      load_scene_text(scene_with("[]", R"([{"vertices": [0], "target": {"obstacle": "ball"}}])"), "z.json", ".");
  EXPECT_EQ(s.cloths[0].pins[0].target.obstacle_index, 0);
  EXPECT_EQ(input_error(scene_with("[]", R"([{"vertices": [0], "target": {"obstacle": "bal"}}])")),
            "z.json:3:99: /cloths/0/pins/0/target/obstacle: no obstacle is named 'bal' (did you mean 'ball'?)");
}

TEST(StickyZoneScene, ErrorsNameTheZoneAndTheKey) {
  const std::string zone = R"({"name": "z", "cloth": "sheet", "target": {"world": true}, "stiffness": 5, )";
  EXPECT_EQ(input_error(scene_with("[" + zone + R"("vertices": {"box": {"min": [5, 5, 5], "max": [6, 6, 6]}}}])")),
            "z.json:5:107: /sticky_zones/0/vertices: sticky zone 'z' selects no vertex");
  EXPECT_EQ(input_error(scene_with("[" + zone + R"("vertices": {"indices": [25]}}])")),
            "z.json:5:120: /sticky_zones/0/vertices/indices/0: expected an integer in [0, 24], got 25");
  EXPECT_EQ(
      input_error(scene_with(
          R"([{"name": "z", "cloth": "shet", "target": {"world": true}, "stiffness": 5, "vertices": {"indices": [0]}}])")),
      "z.json:5:43: /sticky_zones/0/cloth: no cloth is named 'shet' (did you mean 'sheet'?)");
  EXPECT_EQ(input_error(scene_with("[" + zone + R"("vertices": {"indices": [0]}, "frames": [5, 5]}])")),
            "z.json:5:135: /sticky_zones/0/frames: expected [first, last] with first < last, got [5, 5]");
  EXPECT_EQ(
      input_error(scene_with(
          R"([{"name": "z", "cloth": "sheet", "target": {"world": false}, "stiffness": 5, "vertices": {"indices": [0]}}])")),
      "z.json:5:72: /sticky_zones/0/target/world: expected true (or an \"obstacle\" to hold to), got false");
  EXPECT_EQ(
      input_error(scene_with("[" + zone + R"("vertices": {"indices": [0]}, "frames": [2, 6], "fade_frames": 3}])")),
      "z.json:5:158: /sticky_zones/0/fade_frames: expected at most 2 (half the window of 4 frames), got 3");
  EXPECT_EQ(
      input_error(scene_with(
          R"([{"name": "z", "cloth": "sheet", "target": {"obstacle": "bal"}, "stiffness": 5, "vertices": {"indices": [0]}}])")),
      "z.json:5:75: /sticky_zones/0/target/obstacle: no obstacle is named 'bal' (did you mean 'ball'?)");
  // Every vertex it selects is pinned: the zone would hold nothing.
  EXPECT_EQ(input_error(scene_with("[" + zone + R"("vertices": {"indices": [0]}}])", R"([{"vertices": [0]}])")),
            "z.json:5:107: /sticky_zones/0/vertices: sticky zone 'z' selects only pinned vertices");
}

TEST(StickyZoneScene, PinnedVerticesAreLeftToTheirPinsWithAWarning) {
  const Scene s =
      load_scene_text(scene_with(R"([{"name": "z", "cloth": "sheet", "target": {"world": true}, "stiffness": 5,
                     "vertices": {"indices": [0, 1]}}])",
                                 R"([{"vertices": [0]}])"),
                      "z.json", ".");
  EXPECT_EQ(s.sticky_zones[0].vertices, (std::vector<int>{1}));
  ASSERT_EQ(s.warnings.size(), 1u);
  EXPECT_NE(s.warnings[0].find("/sticky_zones/0/vertices: warning: 1 selected vertices are pinned"), std::string::npos)
      << s.warnings[0];
}

}  // namespace
}  // namespace weft::scene
