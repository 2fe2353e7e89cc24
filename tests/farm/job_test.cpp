// The job description: frame chunks, farm.json round trip, the Slurm submissions (arrays, chains, collect) with a
// stand-in for sbatch, and how statuses of killed tasks are reported.
#include <gtest/gtest.h>

#include <set>

#include "../support/files_and_tolerances.hpp"
#include "weft/core/error.hpp"
#include "weft/farm/build_job.hpp"
#include "weft/farm/slurm.hpp"
#include "weft/farm/status.hpp"

namespace {

using namespace weft::farm;

Job wedge_of(int n, const std::string& dir) {
  WedgeManifest m;
  for (int k = 0; k < n; ++k) m.variants.push_back({"v" + std::to_string(k), "/s/v" + std::to_string(k) + ".json", {}});
  return wedge_job(m, {"/bin/weft", dir, dir + "/wedge.json"});
}

TEST(FarmJob, FrameChunksCoverTheShotInOrder) {
  EXPECT_EQ(frame_chunks(1, 12, 2), (std::vector<std::pair<int, int>>{{1, 6}, {7, 12}}));
  EXPECT_EQ(frame_chunks(1, 10, 3), (std::vector<std::pair<int, int>>{{1, 4}, {5, 7}, {8, 10}}));
  EXPECT_THROW(frame_chunks(1, 2, 3), weft::InputError);
}

TEST(FarmJob, RoundTripsThroughFarmJson) {
  const std::string dir = weft::test_support::fresh_temp_dir("weft_farm_tests");
  Job job = shot_job("/s/shot.json", 1, 12, 3, {"/bin/weft", dir, "/s/shot.json"});
  job.scheduler = "slurm";
  write_job(job);
  const Job back = read_job(dir);
  EXPECT_EQ(to_json(back), to_json(job));
  ASSERT_EQ(back.tasks.size(), 3u);
  EXPECT_EQ(back.tasks[2].depends_on, std::vector<std::string>{"chunk_2"});
  EXPECT_EQ(back.tasks[1].steps[0], (std::vector<std::string>{"/bin/weft", "run", "/s/shot.json", "-o", dir + "/shot",
                                                              "--resume", "--frames", "5:8"}));
  EXPECT_EQ(back.collect.steps[0], (std::vector<std::string>{"/bin/weft", "farm", "collect", dir}));
}

// Records each sbatch command line and answers job ids 100, 101, ...
struct FakeSbatch {
  std::vector<std::vector<std::string>> calls;
  std::string operator()(const std::vector<std::string>& argv) {
    calls.push_back(argv);
    return std::to_string(100 + calls.size() - 1);
  }
};

TEST(FarmSlurm, AWedgeIsOneArrayThenACollectJobAfterIt) {
  const Job job = wedge_of(4, "/f");
  FakeSbatch fake;
  SlurmOptions options;
  options.jobs = 2;
  options.partition = "p";
  options.time = "10:00";
  const SlurmRecord r = submit_to_slurm(job, {"v0", "v1", "v2", "v3"}, options, std::ref(fake));
  ASSERT_EQ(fake.calls.size(), 2u);
  EXPECT_EQ(fake.calls[0],
            (std::vector<std::string>{"sbatch", "--parsable", "--job-name=weft-wedge", "--chdir=/f", "--partition=p",
                                      "--time=10:00", "--array=0-3%2", "/f/slurm/array.sh"}));
  EXPECT_EQ(fake.calls[1].back(), "collect");
  EXPECT_NE(std::find(fake.calls[1].begin(), fake.calls[1].end(), "--dependency=afterany:100"), fake.calls[1].end());
  EXPECT_EQ(r.jobs.at("v2"), "100_2");
  EXPECT_EQ(r.jobs.at("collect"), "101");
}

TEST(FarmSlurm, ResubmittingFailedTasksArraysOnlyTheirIndices) {
  FakeSbatch fake;
  const SlurmRecord r = submit_to_slurm(wedge_of(4, "/f"), {"v3", "v1"}, {}, std::ref(fake));
  EXPECT_EQ(fake.calls[0][4], "--array=1,3");
  EXPECT_EQ(r.jobs.at("v3"), "100_3");
}

TEST(FarmSlurm, ChunksAreChainedAfterOk) {
  FakeSbatch fake;
  const Job job = shot_job("/s/shot.json", 1, 12, 3, {"/bin/weft", "/f", "/s/shot.json"});
  submit_to_slurm(job, {"chunk_1", "chunk_2", "chunk_3"}, {}, std::ref(fake));
  ASSERT_EQ(fake.calls.size(), 4u);
  EXPECT_EQ(std::count(fake.calls[0].begin(), fake.calls[0].end(), "--dependency=afterok:100"), 0);
  EXPECT_EQ(fake.calls[1][4], "--dependency=afterok:100");
  EXPECT_EQ(fake.calls[2][4], "--dependency=afterok:101");
  EXPECT_EQ(fake.calls[3][4], "--dependency=afterany:100:101:102");
  EXPECT_EQ(fake.calls[2].back(), "chunk_3");
}

TEST(FarmSlurm, ParsesSbatchAndSqueueOutput) {
  EXPECT_EQ(parse_sbatch_job_id("42\n"), "42");
  EXPECT_EQ(parse_sbatch_job_id("42;cluster\n"), "42");
  EXPECT_THROW(parse_sbatch_job_id("sbatch: error: invalid partition\n"), weft::IoError);
  EXPECT_EQ(parse_squeue_ids("  12_0\n12_1\n13\n"), (std::set<std::string>{"12_0", "12_1", "13"}));
}

TEST(FarmStatus, ARunningTaskWhoseProcessOrJobIsGoneIsReportedFailed) {
  TaskStatus s;
  s.id = "t";
  s.state = State::kRunning;
  s.host = "here";
  s.pid = 4242;
  Liveness live;
  live.host = "here";
  live.is_pid_alive = [](long) { return false; };
  EXPECT_EQ(reported_status(s, "", live).state, State::kFailed);
  live.is_pid_alive = [](long) { return true; };
  EXPECT_EQ(reported_status(s, "", live).state, State::kRunning);
  // Another host's process is not ours to judge.
  s.host = "elsewhere";
  live.is_pid_alive = [](long) { return false; };
  EXPECT_EQ(reported_status(s, "", live).state, State::kRunning);
  // Under Slurm, the job list decides: a task still queued whose job is gone never ran.
  s.state = State::kQueued;
  live.slurm_jobs = std::set<std::string>{"7_1"};
  EXPECT_EQ(reported_status(s, "7_1", live).state, State::kQueued);
  const TaskStatus gone = reported_status(s, "7_2", live);
  EXPECT_EQ(gone.state, State::kFailed);
  EXPECT_NE(gone.reason.find("never ran"), std::string::npos) << gone.reason;
  // A task that recorded its end keeps it.
  s.state = State::kDone;
  EXPECT_EQ(reported_status(s, "7_2", live).state, State::kDone);
}

TEST(FarmStatus, ATaskQueuedForALocalSchedulerThatIsGoneNeverRan) {
  TaskStatus s;
  s.id = "t";
  s.host = "here";
  s.pid = 4242;  // the local scheduler's
  Liveness live;
  live.host = "here";
  live.is_pid_alive = [](long) { return true; };
  EXPECT_EQ(reported_status(s, "", live).state, State::kQueued);
  live.is_pid_alive = [](long) { return false; };
  const TaskStatus gone = reported_status(s, "", live);
  EXPECT_EQ(gone.state, State::kFailed);
  EXPECT_NE(gone.reason.find("never ran: the local scheduler (process 4242 on here) is gone"), std::string::npos)
      << gone.reason;
}

TEST(FarmStatus, RoundTripsThroughStatusJson) {
  const std::string dir = weft::test_support::fresh_temp_dir("weft_farm_tests");
  TaskStatus s;
  s.id = "v0";
  s.state = State::kFailed;
  s.exit_code = 5;
  s.wall_seconds = 1.5;
  s.slurm_job = "12_0";
  s.log = log_path(dir, "v0");
  write_status(dir, s);
  const auto back = read_status(dir, "v0");
  ASSERT_TRUE(back);
  EXPECT_EQ(back->state, State::kFailed);
  EXPECT_EQ(back->exit_code, 5);
  EXPECT_EQ(back->slurm_job, "12_0");
  EXPECT_FALSE(read_status(dir, "v1"));
}

}  // namespace
