// The farm on a real Slurm: scripts/slurm-local.sh brings up munge, slurmctld and slurmd for this machine; a
// 4-variant wedge runs as a job array and a shot as 2 chained chunks whose cache equals one local run; a task
// cancelled with scancel while it runs is reported failed and `resubmit --failed` completes it. Slurm missing is a
// failure, not a skip: scripts/setup.sh installs it.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "cli_util.hpp"
#include "slurm_util.hpp"

namespace {

namespace fs = std::filesystem;
using weft::app::test::kSmallDrape;
using weft::app::test::read;
using weft::app::test::run_shell;
using weft::app::test::run_weft;
using weft::app::test::write;

class SlurmFarm : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // Under /tmp, not TempDir(): munge's socket path must stay short. The pid keeps parallel test processes apart.
    state_ = "/tmp/weft_slurm_" + std::to_string(getpid());
    const std::string script = std::string(WEFT_SOURCE_DIR) + "/scripts/slurm-local.sh";
    ASSERT_TRUE(fs::exists(script)) << script << " is missing";
    const auto r = run_shell(script + " start " + state_);
    ASSERT_EQ(r.exit_code, 0) << "slurm-local.sh start failed (are slurm-wlm and munge installed? scripts/setup.sh "
                                 "installs them):\n"
                              << r.output;
    // env.sh holds "export SLURM_CONF=..." for the client commands, weft's sbatch and squeue among them.
    const std::string env = read(fs::path(state_) / "env.sh");
    const auto at = env.find("SLURM_CONF=");
    ASSERT_NE(at, std::string::npos) << env;
    std::string conf = env.substr(at + 11);
    conf = conf.substr(0, conf.find_first_of("\n "));
    setenv("SLURM_CONF", conf.c_str(), 1);
    is_started_ = true;
  }

  static void TearDownTestSuite() {
    if (!is_started_) return;
    const auto r = run_shell(std::string(WEFT_SOURCE_DIR) + "/scripts/slurm-local.sh stop " + state_);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    unsetenv("SLURM_CONF");
    // The daemons' logs stay for a failed run; a clean one leaves nothing behind.
    if (r.exit_code == 0 && !::testing::UnitTest::GetInstance()->Failed()) fs::remove_all(state_);
  }

  void SetUp() override {
    ASSERT_TRUE(is_started_) << "Slurm did not start";
    dir_ = weft::app::test::temp_dir();
  }

  void TearDown() override { weft::app::test::print_cluster_logs_on_failure(state_); }

  static inline std::string state_;
  static inline bool is_started_ = false;
  fs::path dir_;
};

TEST_F(SlurmFarm, AWedgeArrayAndAChunkedShotFinishAndTheShotEqualsOneRun) {
  const fs::path scene = write(dir_ / "s.json", kSmallDrape);
  auto r = run_weft("wedge " + scene.string() + " --set /cloths/0/material/bending_stiffness=1e-6,1e-5 --set " +
                    "/frames/end=6,8 -o " + (dir_ / "w").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_weft("farm submit " + (dir_ / "w" / "wedge.json").string() + " --scheduler slurm --time 5");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("--array=0-3"), std::string::npos) << r.output;
  r = run_weft("farm submit " + scene.string() + " --chunks 2 --scheduler slurm -o " + (dir_ / "f").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("--dependency=afterok:"), std::string::npos) << r.output;
  for (const fs::path& farm : {dir_ / "w", dir_ / "f"}) {
    r = run_weft("farm wait " + farm.string() + " --timeout 600");
    EXPECT_EQ(r.exit_code, 0) << r.output << run_weft("farm status " + farm.string()).output;
    r = run_weft("farm status " + farm.string());
    EXPECT_EQ(r.exit_code, 0) << r.output;
  }
  const auto manifest = nlohmann::json::parse(read(dir_ / "w" / "wedge.json"));
  ASSERT_EQ(manifest["variants"].size(), 4u);
  for (const auto& v : manifest["variants"]) {
    const std::string name = v["name"];
    EXPECT_TRUE(fs::exists(dir_ / "w" / "runs" / name / "cache.h5")) << name;
    const auto status = nlohmann::json::parse(read(dir_ / "w" / "tasks" / name / "status.json"));
    EXPECT_EQ(status["state"], "done") << name;
    EXPECT_NE(status["slurm_job"].get<std::string>().find('_'), std::string::npos) << status;  // an array task
  }
  EXPECT_TRUE(fs::exists(dir_ / "w" / "summary.csv"));
  EXPECT_NE(read(dir_ / "f" / "summary.txt").find("frames 1:8, complete"), std::string::npos);
  r = run_weft("run " + scene.string() + " -o " + (dir_ / "single").string() + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_weft("diff " + (dir_ / "single" / "cache.h5").string() + " " + (dir_ / "f" / "shot" / "cache.h5").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST_F(SlurmFarm, AScancelledTaskIsFailedAndResubmitCompletesIt) {
  const fs::path scene = write(dir_ / "s.json", kSmallDrape);
  // The second variant runs 400 frames (a few seconds): long enough to be cancelled while it runs.
  auto r = run_weft("wedge " + scene.string() + " --set /frames/end=6,400 -o " + (dir_ / "w").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_weft("farm submit " + (dir_ / "w" / "wedge.json").string() + " --scheduler slurm");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path log = dir_ / "w" / "tasks" / "v1_end-400" / "log.txt";
  const auto t0 = std::chrono::steady_clock::now();
  while (read(log).find("frame=20 ") == std::string::npos) {
    ASSERT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(300)) << "the task did not start running";
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  const auto jobs = nlohmann::json::parse(read(dir_ / "w" / "slurm.json"))["jobs"];
  r = run_shell("scancel " + jobs["v1_end-400"].get<std::string>());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_weft("farm wait " + (dir_ / "w").string() + " --timeout 300");
  EXPECT_EQ(r.exit_code, 1) << r.output;  // ended, one failed
  r = run_weft("farm status " + (dir_ / "w").string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("v1_end-400 failed:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("3 tasks: 2 done, 1 failed"), std::string::npos) << r.output;
  r = run_weft("farm resubmit " + (dir_ / "w").string() + " --failed");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("--array=1 "), std::string::npos) << r.output;
  r = run_weft("farm wait " + (dir_ / "w").string() + " --timeout 600");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  r = run_weft("farm status " + (dir_ / "w").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(read(log).find("resumed after frame"), std::string::npos);  // the rerun continued from its checkpoint
}

}  // namespace
