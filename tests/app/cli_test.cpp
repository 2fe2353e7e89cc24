// The CLI end to end: exit codes (README.md, "Exit codes"), messages that name the file and field, outputs.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_util.hpp"
#include "weft/cache/hdf5_reader.hpp"

namespace {

namespace fs = std::filesystem;
using weft::app::test::Result;
using weft::app::test::run_weft;
using weft::app::test::temp_dir;
using weft::app::test::write;

// A small valid scene: a 0.5 m sheet over a sphere, 3 frames. `material` and `extra` splice in variations.
std::string scene_text(const std::string& material = R"("preset": "cotton")",
                       const std::string& mesh = R"({"grid": {"size": [0.5, 0.5], "resolution": [6, 6]}})",
                       const std::string& output = R"("hdf5": true, "obj": true)") {
  return R"({
  "frames": {"start": 1, "end": 3, "fps": 24},
  "cloths": [{"name": "sheet", "mesh": )" +
         mesh + R"(,
              "transform": {"translate": [0, 0.3, 0]},
              "material": {)" +
         material + R"(}}],
  "obstacles": [{"name": "ball", "shape": {"sphere": {"radius": 0.2}}}],
  "output": {"dir": "unused", )" +
         output + R"(}
})";
}

// Runs scene `text` in a fresh folder, expects exit `code` and each of `messages` in the output, and returns the
// run.json it wrote (whose totals must carry the same exit code).
nlohmann::json run_expecting(const std::string& text, int code, const std::vector<std::string>& messages) {
  const fs::path dir = temp_dir();
  const fs::path scene = write(dir / "s.json", text);
  const Result r = run_weft("run " + scene.string() + " -o " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, code) << r.output;
  for (const std::string& m : messages) EXPECT_NE(r.output.find(m), std::string::npos) << m << " in " << r.output;
  const nlohmann::json log = nlohmann::json::parse(std::ifstream(dir / "out" / "run.json"));
  EXPECT_EQ(log["totals"]["exit_code"], code);
  return log;
}

TEST(Cli, VersionAndUsage) {
  EXPECT_EQ(run_weft("--version").exit_code, 0);
  EXPECT_NE(run_weft("--version").output.find("weft "), std::string::npos);
  EXPECT_EQ(run_weft("run").exit_code, 2);                 // missing scene argument
  EXPECT_EQ(run_weft("run a.json --bogus").exit_code, 2);  // unknown option
  EXPECT_EQ(run_weft("frobnicate").exit_code, 2);          // unknown subcommand
  EXPECT_EQ(run_weft("--help").exit_code, 0);
}

TEST(Cli, RunWritesTheRequestedOutputs) {
  const fs::path dir = temp_dir();
  const fs::path scene = write(dir / "s.json", scene_text());
  const Result r = run_weft("run " + scene.string() + " -o " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "out" / "cache.h5"));
  for (int f = 1; f <= 3; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "sheet.%04d.obj", f);
    EXPECT_TRUE(fs::exists(dir / "out" / "obj" / name)) << name;
  }
  const nlohmann::json log = nlohmann::json::parse(std::ifstream(dir / "out" / "run.json"));
  ASSERT_EQ(log["frames"].size(), 3u);
  for (const char* key :
       {"frame", "time", "wall_seconds", "substeps", "min_obstacle_distance", "penetrating_vertices", "max_strain"})
    EXPECT_TRUE(log["frames"][1].contains(key)) << key;
  EXPECT_EQ(log["totals"]["exit_code"], 0);
  EXPECT_EQ(log["frames"][0]["substeps"], 0);  // frame `start` is the initial state, written as it is
}

TEST(Cli, OutputsNotAskedForAreNotWritten) {
  const fs::path dir = temp_dir();
  const fs::path scene = write(
      dir / "s.json", scene_text(R"("preset": "cotton")", R"({"grid": {"size": [0.5, 0.5], "resolution": [6, 6]}})",
                                 R"("hdf5": false, "obj": false)"));
  const Result r = run_weft("run " + scene.string() + " -o " + (dir / "out").string() + " --frames 1:2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out" / "cache.h5"));
  EXPECT_FALSE(fs::exists(dir / "out" / "obj"));
  EXPECT_TRUE(fs::exists(dir / "out" / "run.json"));
}

TEST(Cli, CheckPrintsThePlanAndWhatItLeavesOut) {
  const fs::path dir = temp_dir();
  const fs::path scene = write(dir / "s.json", scene_text());
  const Result r = run_weft("check " + scene.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("36 vertices, 50 triangles"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("run   self-collision"), std::string::npos) << r.output;  // on unless the scene says not
  EXPECT_NE(r.output.find("skip  pins"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("run   obstacle contact"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("substeps per frame"), std::string::npos) << r.output;
  std::string text = scene_text();
  text.replace(text.find(R"("frames")"), 0, R"("solver": {"self_collision": false}, )");
  const Result off = run_weft("check " + write(dir / "off.json", text).string());
  ASSERT_EQ(off.exit_code, 0) << off.output;
  EXPECT_NE(off.output.find("skip  self-collision"), std::string::npos) << off.output;
}

TEST(Cli, CheckNamesWhatLimitsTheStepAndRunCountsItPerFrame) {
  const fs::path dir = temp_dir();
  // Cotton on 10 cm edges: the membrane bounds the default scheme's step. A 1 N m board: bending does.
  for (const auto& [material, limit] : {std::pair<std::string, std::string>{R"("preset": "cotton")", "membrane"},
                                        {R"("preset": "cotton", "bending_stiffness": 1)", "bending"}}) {
    const fs::path scene =
        write(dir / "s.json", scene_text(material, R"({"grid": {"size": [0.5, 0.5], "resolution": [6, 6]}})",
                                         R"("hdf5": false, "obj": false)"));
    const Result r = run_weft("check " + scene.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("step limit: " + limit), std::string::npos) << r.output;
    // Every accepted step of a frame is counted once, under what set its dt.
    const Result run = run_weft("run " + scene.string() + " -o " + (dir / "out").string() + " --quiet");
    ASSERT_EQ(run.exit_code, 0) << run.output;
    std::ifstream in(dir / "out" / "run.json");
    const nlohmann::json log = nlohmann::json::parse(in);
    for (const nlohmann::json& f : log["frames"]) {
      int counted = 0;
      for (const auto& [name, steps] : f["step_limits"].items()) counted += steps.get<int>();
      EXPECT_EQ(counted, f["substeps"].get<int>()) << f.dump();
    }
    fs::remove_all(dir / "out");
  }
}

struct BadScene {
  const char* name;
  std::string material;
  std::string mesh;
  int exit_code;
  std::string expected;  // a substring: file, JSON pointer and what was wrong
};

TEST(Cli, BadScenesNameTheFileAndPointer) {
  const std::string grid = R"({"grid": {"size": [0.5, 0.5], "resolution": [6, 6]}})";
  const BadScene cases[] = {
      {"misspelt key", R"("preset": "cotton", "densty": 0.1)", grid, 2,
       "/cloths/0/material/densty: unknown key; did you mean 'density'?"},
      {"wrong type", R"("preset": "cotton", "density": "heavy")", grid, 2, "/cloths/0/material/density: expected"},
      {"negative density", R"("preset": "cotton", "density": -1)", grid, 2,
       "/cloths/0/material/density: expected a number > 0, got -1"},
      {"unknown preset", R"("preset": "denim")", grid, 2, "/cloths/0/material/preset"},
      {"missing mesh", R"("preset": "cotton")", R"({"file": "no_such_mesh.obj"})", 3, "/cloths/0/mesh/file"},
  };
  for (const BadScene& c : cases) {
    const fs::path dir = temp_dir();
    const fs::path scene = write(dir / "bad.json", scene_text(c.material, c.mesh));
    for (const char* command : {"run", "check"}) {
      const Result r = run_weft(std::string(command) + " " + scene.string() + " -o " + (dir / "out").string());
      if (std::string(command) == "check") continue;  // check takes no -o; covered below
      EXPECT_EQ(r.exit_code, c.exit_code) << c.name << ": " << r.output;
      EXPECT_NE(r.output.find(scene.string() + ":"), std::string::npos) << c.name << ": " << r.output;
      EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.name << ": " << r.output;
    }
    const Result checked = run_weft("check " + scene.string());
    EXPECT_EQ(checked.exit_code, c.exit_code) << c.name << ": " << checked.output;
  }
}

TEST(Cli, MissingSceneFileIsAnIoError) {
  const Result r = run_weft("run /nonexistent/scene.json");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("/nonexistent/scene.json"), std::string::npos) << r.output;
}

TEST(Cli, BadFrameRangeIsAUsageError) {
  const fs::path dir = temp_dir();
  const fs::path scene = write(dir / "s.json", scene_text());
  EXPECT_EQ(run_weft("run " + scene.string() + " --frames 2:9 -o " + (dir / "o").string()).exit_code, 2);
  EXPECT_EQ(run_weft("run " + scene.string() + " --frames x -o " + (dir / "o").string()).exit_code, 2);
}

TEST(Cli, UnwritableOutputIsAnIoError) {
  const fs::path dir = temp_dir();
  const fs::path scene = write(dir / "s.json", scene_text());
  write(dir / "file", "not a directory");
  const Result r = run_weft("run " + scene.string() + " -o " + (dir / "file" / "out").string());
  EXPECT_EQ(r.exit_code, 3) << r.output;
}

TEST(Cli, PenetrationAtFrameEndExitsFour) {
  // A pinned vertex held inside the sphere cannot be pushed out: the quality check fails.
  std::string text = scene_text();
  text.replace(text.find(R"("material")"), 0, R"("pins": [{"vertices": [14]}], )");
  text.replace(text.find("[0, 0.3, 0]"), 11, "[0, 0.15, 0]");
  run_expecting(text, 4, {"quality check failed"});
}

TEST(Cli, ClothPulledBeyondTheStrainLimitFinishesWithExitFour) {
  // Two pins pulled apart to twice their distance: no dt keeps the edges within the strain limit, so after the
  // stepper's retries the frame goes on non-strictly; the shot finishes, run.json counts those steps, and the
  // quality check fails the run with exit 4.
  // Without self-collision: yanked to 4.6 times its width, cloth through cloth, its collisions and strain limiting
  // drive each other to 1e5 m/s within frame 2 (exit 1), which issue 29's untangling is to handle.
  std::string text = scene_text();
  text.replace(text.find(R"("frames")"), 0, R"("solver": {"self_collision": false}, )");
  text.replace(text.find(R"("material")"), 0,
               R"("pins": [{"vertices": [0]}, {"vertices": [5], "motion": [{"time": 0, "translate": [0, 0, 0]},
                  {"time": 0.05, "translate": [1, 0, 0]}]}], )");
  const nlohmann::json log = run_expecting(text, 4, {"quality check failed"});
  EXPECT_GT(log["frames"][2]["strain_exceeded_steps"].get<int>(), 0);
}

TEST(Cli, SolverFailureBelowDtMinExitsOne) {
  // Gravity of 1e306 m/s^2: within a step the cloth is too fast for any dt above dt_min.
  std::string text = scene_text();
  text.replace(text.find(R"("frames")"), 0, R"("solver": {"dt_min": 1e-5}, "gravity": [0, -1e306, 0], )");
  run_expecting(text, 1, {"frame 2", "below solver.dt_min"});
}

TEST(Cli, SameCacheWhateverTheThreadCount) {
  // Fixed-order sums everywhere: positions are bitwise equal for 1 and 2 threads and on a repeat.
  const fs::path dir = temp_dir();
  std::string text = scene_text();
  text.replace(text.find(R"("end": 3)"), 8, R"("end": 12)");
  text.replace(text.find("[0.5, 0.5], \"resolution\": [6, 6]"), 32, "[0.5, 0.5], \"resolution\": [16, 16]");
  const fs::path scene = write(dir / "s.json", text);
  for (const char* run : {"t1 --threads 1", "t2 --threads 2", "t2b --threads 2"}) {
    const std::string name(run, std::string(run).find(' '));
    ASSERT_EQ(run_weft("run " + scene.string() + " -o " + (dir / name).string() + std::string(run).substr(name.size()))
                  .exit_code,
              0);
  }
  weft::cache::Hdf5Reader one((dir / "t1" / "cache.h5").string());
  for (const char* other : {"t2", "t2b"}) {
    weft::cache::Hdf5Reader two((dir / other / "cache.h5").string());
    ASSERT_EQ(one.frame_count(), 12);
    ASSERT_EQ(two.frame_count(), 12);
    for (int k = 0; k < 12; ++k) {
      const weft::Vec3s a = one.positions(0, k), b = two.positions(0, k);
      ASSERT_EQ(a.size(), b.size());
      for (size_t i = 0; i < a.size(); ++i)
        ASSERT_TRUE(a[i] == b[i]) << other << " frame " << k << " vertex " << i;  // bitwise, by design
    }
  }
}

TEST(Cli, ClothFallsOnAMeshObstacleThroughItsDistanceField) {
  // A closed 0.4 m cube as an OBJ file: the obstacle becomes an OpenVDB narrow-band SDF.
  const fs::path dir = temp_dir();
  write(dir / "cube.obj", R"(v -0.2 -0.2 -0.2
v 0.2 -0.2 -0.2
v 0.2 0.2 -0.2
v -0.2 0.2 -0.2
v -0.2 -0.2 0.2
v 0.2 -0.2 0.2
v 0.2 0.2 0.2
v -0.2 0.2 0.2
f 1 3 2
f 1 4 3
f 5 6 7
f 5 7 8
f 1 2 6
f 1 6 5
f 4 8 7
f 4 7 3
f 1 5 8
f 1 8 4
f 2 3 7
f 2 7 6
)");
  const fs::path scene = write(dir / "s.json", R"({
  "frames": {"end": 12, "fps": 24},
  "cloths": [{"name": "sheet", "mesh": {"grid": {"size": [0.6, 0.6], "resolution": [13, 13]}},
              "transform": {"translate": [0, 0.3, 0]}, "material": {"preset": "cotton"}}],
  "obstacles": [{"name": "cube", "shape": {"mesh": {"file": "cube.obj", "sdf": {"voxel_size": 0.005}}}}],
  "output": {"dir": "out", "hdf5": false}
})");
  const Result plan = run_weft("check " + scene.string());
  ASSERT_EQ(plan.exit_code, 0) << plan.output;
  EXPECT_NE(plan.output.find("run   mesh obstacle SDF"), std::string::npos) << plan.output;
  const Result r = run_weft("run " + scene.string() + " -o " + (dir / "out").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json log = nlohmann::json::parse(std::ifstream(dir / "out" / "run.json"));
  const nlohmann::json& last = log["frames"].back();
  // The sheet has landed on the top face (y = 0.2): its lowest vertex is within the band, none inside.
  EXPECT_EQ(last["penetrating_vertices"], 0);
  EXPECT_GE(last["min_obstacle_distance"].get<double>(), 0.0);
  EXPECT_LT(last["min_obstacle_distance"].get<double>(), 0.01);
}

TEST(Cli, MissingObstacleMeshIsAnIoErrorNamingThePointer) {
  const fs::path dir = temp_dir();
  const fs::path scene = write(dir / "s.json", R"({
  "frames": {"end": 2},
  "cloths": [{"name": "sheet", "mesh": {"grid": {"size": [0.6, 0.6], "resolution": [4, 4]}}, "material": {"preset": "cotton"}}],
  "obstacles": [{"name": "body", "shape": {"mesh": {"file": "nobody.obj"}}}]
})");
  const Result r = run_weft("check " + scene.string());
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("/obstacles/0/shape/mesh/file"), std::string::npos) << r.output;
}

}  // namespace
