// The shipped sticky_cape scene: its plan runs the sticky-zone stage, and a reduced run (coarse cape, a short
// window) holds the shoulder strip in its window, lets go after it, and reports both in run.json.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_util.hpp"

namespace {

namespace fs = std::filesystem;
using weft::app::test::run_weft;
using weft::app::test::temp_dir;
using weft::app::test::write;

const std::string kScene = std::string(WEFT_SOURCE_DIR) + "/scenes/sticky_cape.json";

TEST(StickyCape, PlanShowsTheZone) {
  const auto r = run_weft("check " + kScene);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("run   sticky zones       1 zones (1 on obstacles)"), std::string::npos) << r.output;
}

TEST(StickyCape, ReducedRunHoldsInTheWindowAndLetsGoAfter) {
  nlohmann::json s = nlohmann::json::parse(std::ifstream(kScene));
  s["frames"]["end"] = 22;
  s["cloths"][0]["mesh"]["grid"]["resolution"] = {16, 16};
  s["obstacles"][0]["shape"]["mesh"]["file"] = std::string(WEFT_SOURCE_DIR) + "/assets/characters/BCN_Epileptic.X";
  s["sticky_zones"][0]["frames"] = {14, 20};
  s["sticky_zones"][0]["fade_frames"] = 2;
  const fs::path dir = temp_dir();
  const fs::path path = write(dir / "s.json", s.dump());
  const auto r = run_weft("run " + path.string() + " -o " + (dir / "out").string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json log = nlohmann::json::parse(std::ifstream(dir / "out" / "run.json"));
  for (const auto& f : log["frames"]) {
    const int frame = f["frame"].get<int>(), held = f["held_attachments"].get<int>();
    EXPECT_EQ(f["broken_attachments"].get<int>(), 0) << "frame " << frame;  // resting on the shoulders: no pull
    EXPECT_EQ(f["penetrating_vertices"].get<int>(), 0) << "frame " << frame;
    if (frame > 14 && frame <= 20) {  // bound by the first step after frame 14, the window's opening
      EXPECT_GT(held, 0) << "frame " << frame;
    } else {
      EXPECT_EQ(held, 0) << "frame " << frame;
    }
  }
}

}  // namespace
