// weft study end to end on a small drape: every run finishes, the error against the reference falls as the
// settings get finer, and the CSV and the plot are written.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "cli_util.hpp"

namespace {

namespace fs = std::filesystem;
using weft::app::test::run_weft;
using weft::app::test::temp_dir;
using weft::app::test::write;

TEST(StudyCli, ErrorFallsWithRunTimeAndTheOutputsAreWritten) {
  const fs::path dir = temp_dir();
  const fs::path scene = write(dir / "drape.json", R"({"frames": {"end": 8},
    "cloths": [{"name": "sheet", "mesh": {"grid": {"size": [1, 1], "resolution": [12, 12]}},
                "transform": {"translate": [0, 0.6, 0]}, "material": {"preset": "cotton"}}],
    "obstacles": [{"name": "ball", "shape": {"sphere": {"radius": 0.25}}, "transform": {"translate": [0, 0.25, 0]}}]})");
  const auto r = run_weft("study " + scene.string() + " -o " + (dir / "study").string() + " --jobs 2 --levels 3");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream csv(dir / "study" / "study.csv");
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("name,integrator,dt_max_s,cg_tolerance,is_reference,exit_code,wall_seconds", 0), 0u) << line;
  std::vector<double> error, be_error;  // per rung, Bridson 2003 and backward Euler
  while (std::getline(csv, line)) {
    std::vector<std::string> cell;
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, ',');) cell.push_back(c);
    ASSERT_EQ(cell.size(), 18u) << line;
    EXPECT_EQ(cell[15], "-1") << line;                          // no predictable horizon: the whole shot is predictable
    EXPECT_EQ(cell[5], "0") << line;                            // exit code
    if (cell[0].find("nudged") != std::string::npos) continue;  // the chaos-floor twin, not a rung
    if (cell[4] == "0") (cell[1] == "backward_euler" ? be_error : error).push_back(std::stod(cell[8]));
  }
  ASSERT_EQ(error.size(), 3u);
  // Halving dt and the solver tolerance lowers the max deviation from the reference each time.
  EXPECT_GT(error[0], error[1]);
  EXPECT_GT(error[1], error[2]);
  EXPECT_GT(error[2], 0.0);
  ASSERT_EQ(be_error.size(), 3u);
  EXPECT_GT(be_error[0], be_error[2]);  // backward Euler converges to the reference too
  std::ifstream svg(dir / "study" / "study.svg");
  std::stringstream text;
  text << svg.rdbuf();
  EXPECT_NE(text.str().find("</svg>"), std::string::npos);
  // This drape does not amplify a 1 nm nudge: its chaos floor is far below every rung's error.
  EXPECT_NE(r.output.find("chaos floor: a 1e-09 m nudge"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("predictable horizon: the whole shot"), std::string::npos) << r.output;
}

}  // namespace
