// The farm end to end with the local scheduler: a wedge, a chunked shot equal to one run bit for bit, a killed
// task reported with its log and rerun by resubmit, regression suites passing and failing, a study prepared and
// collected equal to `weft study`, and bad input (no partial manifest, sbatch errors).
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "cli_util.hpp"

namespace {

namespace fs = std::filesystem;
using weft::app::test::kSmallDrape;
using weft::app::test::read;
using weft::app::test::run_shell;
using weft::app::test::run_weft;
using weft::app::test::temp_dir;
using weft::app::test::write;

int count_of(const std::string& text, const std::string& word) {
  int n = 0;
  for (auto at = text.find(word); at != std::string::npos; at = text.find(word, at + 1)) ++n;
  return n;
}

TEST(FarmCli, ALocalWedgeOfFourVariantsEndsWithEveryTaskDone) {
  const fs::path dir = temp_dir();
  const fs::path scene = write(dir / "s.json", kSmallDrape);
  auto r = run_weft("wedge " + scene.string() + " --set /cloths/0/material/bending_stiffness=1e-6,1e-5 --set " +
                    "/frames/end=6,8 -o " + (dir / "w").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_weft("farm submit " + (dir / "w" / "wedge.json").string() + " --scheduler local --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* v : {"v0_bending_stiffness-1e-6_end-6", "v1_bending_stiffness-1e-6_end-8",
                        "v2_bending_stiffness-1e-5_end-6", "v3_bending_stiffness-1e-5_end-8"})
    EXPECT_TRUE(fs::exists(dir / "w" / "runs" / v / "cache.h5")) << v;
  const std::string csv = read(dir / "w" / "summary.csv");
  EXPECT_EQ(count_of(csv, "\n"), 5) << csv;  // header and 4 tasks
  EXPECT_EQ(count_of(csv, ",done,0,"), 4) << csv;
  r = run_weft("farm status " + (dir / "w").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("5 tasks: 5 done, 0 failed, 0 queued or running"), std::string::npos) << r.output;
}

TEST(FarmCli, AShotInTwoChunksEqualsOneRunBitForBit) {
  const fs::path dir = temp_dir();
  const fs::path scene = write(dir / "s.json", kSmallDrape);
  auto r = run_weft("farm submit " + scene.string() + " --chunks 2 --scheduler local -o " + (dir / "f").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("frames 1:8, complete"), std::string::npos) << r.output;
  EXPECT_NE(read(dir / "f" / "tasks" / "chunk_2" / "log.txt").find("resumed after frame 4"), std::string::npos);
  r = run_weft("run " + scene.string() + " -o " + (dir / "single").string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_weft("diff " + (dir / "single" / "cache.h5").string() + " " + (dir / "f" / "shot" / "cache.h5").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;  // tolerance 0: the same positions
}

TEST(FarmCli, AKilledTaskIsReportedWithItsLogTailAndResubmitCompletesIt) {
  const fs::path dir = temp_dir();
  const fs::path scene = write(dir / "s.json", kSmallDrape);
  auto r = run_weft("wedge " + scene.string() + " --set /frames/end=4,8 -o " + (dir / "w").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The 8-frame run kills itself with SIGKILL while writing frame 6 (run_command's crash-test hook).
  r = run_shell("WEFT_TEST_KILL=cache-write:6 " + std::string(WEFT_BINARY) + " farm submit " +
                (dir / "w" / "wedge.json").string() + " --scheduler local");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  r = run_weft("farm status " + (dir / "w").string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("v1_end-8 failed: step 1 (run) exited with 137 (signal 9)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("| frame=5 "), std::string::npos) << r.output;  // the log's tail
  EXPECT_NE(r.output.find("3 tasks: 2 done, 1 failed"), std::string::npos) << r.output;
  r = run_weft("farm resubmit " + (dir / "w").string() + " --failed");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("resubmitting 1 tasks: v1_end-8"), std::string::npos) << r.output;
  r = run_weft("farm status " + (dir / "w").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  // The rerun resumed from the checkpoint of frame 5 and the cache equals an uninterrupted run.
  EXPECT_NE(read(dir / "w" / "tasks" / "v1_end-8" / "log.txt").find("resumed after frame 5"), std::string::npos);
  r = run_weft("run " + (dir / "w" / "v1_end-8.json").string() + " -o " + (dir / "single").string() + " --quiet");
  r = run_weft("diff " + (dir / "single" / "cache.h5").string() + " " +
               (dir / "w" / "runs" / "v1_end-8" / "cache.h5").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST(FarmCli, RegressPassesOnItsGoldenCacheAndFailsOnAnother) {
  const fs::path dir = temp_dir();
  const fs::path scene = write(dir / "s.json", kSmallDrape);
  std::string stiff = kSmallDrape;
  stiff.replace(stiff.find("1e-6"), 4, "1e-4");
  write(dir / "stiff.json", stiff);
  auto r = run_weft("run " + scene.string() + " -o " + (dir / "golden").string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path pass = write(dir / "pass.json", R"({"scenes": [{"scene": "s.json", "golden": "golden/cache.h5"}]})");
  r = run_weft("regress " + pass.string() + " -o " + (dir / "r1").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("pass"), std::string::npos) << r.output;
  // Stiffer bending moves the drape by far more than 1 um; within 1 m it passes.
  const fs::path fail = write(dir / "fail.json", R"({"tol_abs": 1e-6, "scenes": [
      {"name": "same", "scene": "s.json", "golden": "golden/cache.h5"},
      {"name": "stiff", "scene": "stiff.json", "golden": "golden/cache.h5"},
      {"name": "loose", "scene": "stiff.json", "golden": "golden/cache.h5", "tol_abs": 1}]})");
  r = run_weft("regress " + fail.string() + " -o " + (dir / "r2").string() + " --jobs 2");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const std::string csv = read(dir / "r2" / "summary.csv");
  EXPECT_NE(csv.find("same,done,0,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("stiff,failed,1,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("loose,done,0,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",FAIL,"), std::string::npos) << csv;
  // An identical rerun deviates by nothing, and the summary shows the suite's tolerance it was held to.
  EXPECT_NE(csv.find(",pass,0.000e+00,1.000e-06,0,"), std::string::npos) << csv;
}

TEST(FarmCli, RegressWithAMissingGoldenCacheRunsNothing) {
  const fs::path dir = temp_dir();
  write(dir / "s.json", kSmallDrape);
  const fs::path suite = write(dir / "suite.json", R"({"scenes": [{"scene": "s.json", "golden": "none.h5"}]})");
  const auto r = run_weft("regress " + suite.string() + " -o " + (dir / "r").string());
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("weft: error: " + suite.string() + ": /scenes/0 (s): golden cache '" +
                          (dir / "none.h5").string() + "' does not exist"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "r"));
}

TEST(FarmCli, AStudyPreparedFarmedAndCollectedEqualsWeftStudy) {
  const fs::path dir = temp_dir();
  const fs::path scene = write(dir / "s.json", kSmallDrape);
  auto r = run_weft("study " + scene.string() + " -o " + (dir / "direct").string() + " --levels 1");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_weft("study " + scene.string() + " -o " + (dir / "farmed").string() + " --levels 1 --prepare");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(dir / "farmed" / "study.csv"));
  r = run_weft("farm submit " + (dir / "farmed" / "study.json").string() + " --scheduler local --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // The same errors per run: the columns after wall time and substeps, but for the Pareto flag (column 14), which
  // depends on the wall times.
  const auto errors = [](const std::string& csv) {
    std::string out;
    std::istringstream lines(csv);
    for (std::string line; std::getline(lines, line);) {
      std::vector<std::string> cells;
      std::stringstream s(line);
      for (std::string c; std::getline(s, c, ',');) cells.push_back(c);
      out += cells[0] + "," + cells[5];
      for (std::size_t k = 8; k < cells.size(); ++k)
        if (k != 14) out += "," + cells[k];
      out += "\n";
    }
    return out;
  };
  const std::string direct = errors(read(dir / "direct" / "study.csv"));
  EXPECT_EQ(count_of(direct, "\n"), 5) << direct;
  EXPECT_EQ(errors(read(dir / "farmed" / "study.csv")), direct);
  EXPECT_TRUE(fs::exists(dir / "farmed" / "study.svg"));
}

TEST(FarmCli, BadWedgeInputLeavesNoManifest) {
  const fs::path dir = temp_dir();
  const fs::path scene = write(dir / "s.json", kSmallDrape);
  auto r = run_weft("wedge " + scene.string() + " --set /cloths/0/material/bending_stifness=1e-6 -o " +
                    (dir / "w").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("weft: error: wedge: /cloths/0/material/bending_stifness: no such key in " + scene.string() +
                          " (did you mean 'bending_stiffness'?)"),
            std::string::npos)
      << r.output;
  r = run_weft("wedge " + scene.string() + " --set /frames/end=4,six -o " + (dir / "w").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("wedge: /frames/end: expected a number (as the scene has 8), got 'six'"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "w" / "wedge.json"));
  r = run_weft("farm submit " + scene.string() + " --scheduler local");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("a scene; give --chunks K"), std::string::npos) << r.output;
}

TEST(FarmCli, AnSbatchErrorIsExit3WithItsMessageAndLeavesNoJob) {
  const fs::path dir = temp_dir();
  const fs::path scene = write(dir / "s.json", kSmallDrape);
  fs::create_directories(dir / "bin");
  write(dir / "bin" / "sbatch", "#!/bin/sh\necho 'sbatch: error: invalid partition specified: gpu' >&2\nexit 1\n");
  fs::permissions(dir / "bin" / "sbatch", fs::perms::owner_all);
  auto r = run_shell("PATH=" + (dir / "bin").string() + ":$PATH " + WEFT_BINARY + " farm submit " + scene.string() +
                     " --chunks 2 --scheduler slurm --partition gpu -o " + (dir / "f").string());
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("sbatch failed (exit 1): sbatch: error: invalid partition specified: gpu"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "f"));  // the folder this submit made, with its statuses and batch scripts
  // No sbatch at all.
  r = run_shell("PATH=/nonexistent " + std::string(WEFT_BINARY) + " farm submit " + scene.string() +
                " --chunks 2 --scheduler slurm -o " + (dir / "g").string());
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("cannot run 'sbatch': No such file or directory (not found in PATH)"), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir / "g"));
  // Into a folder that was there: only what the submit wrote goes.
  fs::create_directories(dir / "h");
  write(dir / "h" / "notes.txt", "kept");
  r = run_shell("PATH=" + (dir / "bin").string() + ":$PATH " + WEFT_BINARY + " farm submit " + scene.string() +
                " --chunks 2 --scheduler slurm -o " + (dir / "h").string());
  EXPECT_EQ(r.exit_code, 3) << r.output;
  std::vector<std::string> left;
  for (const auto& entry : fs::directory_iterator(dir / "h")) left.push_back(entry.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{"notes.txt"});
}

}  // namespace
