// `weft farm status` and `wait` as library calls: counts, the status text and the wait's timeout.
#include "weft/farm/status_report.hpp"

#include <gtest/gtest.h>

#include "../support/files_and_tolerances.hpp"
#include "weft/farm/build_job.hpp"
#include "weft/farm/status.hpp"

namespace {

using namespace weft::farm;

// A local wedge of three tasks in `dir`: v0 done, v1 failed with a log, v2 and the collect step queued by a
// scheduler of no host (so never judged gone).
Job three_tasks(const std::string& dir) {
  WedgeManifest m;
  for (int k = 0; k < 3; ++k) m.variants.push_back({"v" + std::to_string(k), "/s/v" + std::to_string(k) + ".json", {}});
  Job job = wedge_job(m, {"/bin/weft", dir, dir + "/wedge.json"});
  job.scheduler = "local";
  write_job(job);
  for (const char* id : {"v0", "v1", "v2", "collect"}) {
    TaskStatus s;
    s.id = id;
    s.log = log_path(dir, id);
    if (s.id == "v0") s.state = State::kDone, s.exit_code = 0;
    if (s.id == "v1") s.state = State::kFailed, s.exit_code = 1, s.reason = "step 1 exited 1";
    write_status(dir, s);
  }
  weft::test_support::write_file(log_path(dir, "v1"), "first line\nlast line\n");
  return job;
}

TEST(FarmStatusReport, CountsTasksAndShowsEachFailureWithItsLogTail) {
  const std::string dir = weft::test_support::fresh_temp_dir("weft_farm_tests");
  three_tasks(dir);
  const StatusReport r = status_report(dir);
  EXPECT_EQ(r.statuses.size(), 4u);  // the collect step last
  EXPECT_EQ(r.statuses.back().id, "collect");
  EXPECT_EQ(r.failed, 1);
  EXPECT_EQ(r.pending, 2);
  EXPECT_EQ(r.text.rfind(dir + " (wedge, local)\n", 0), 0u) << r.text;
  EXPECT_NE(r.text.find("\nv1 failed: step 1 exited 1\n  last lines of " + log_path(dir, "v1") +
                        ":\n  | first line\n  | last line\n"),
            std::string::npos)
      << r.text;
  EXPECT_NE(r.text.find("\n4 tasks: 1 done, 1 failed, 2 queued or running\n"
                        "rerun the failed ones with: weft farm resubmit " +
                        dir + " --failed\n"),
            std::string::npos)
      << r.text;
}

TEST(FarmStatusReport, WaitReturnsAtItsTimeoutWithTheTasksStillPending) {
  const std::string dir = weft::test_support::fresh_temp_dir("weft_farm_tests");
  three_tasks(dir);
  StatusReport r = wait_for_job(dir, 0.0);
  EXPECT_EQ(r.pending, 2);
  EXPECT_EQ(r.failed, 1);
  for (const char* id : {"v2", "collect"}) {
    TaskStatus s;
    s.id = id;
    s.state = State::kDone;
    s.exit_code = 0;
    write_status(dir, s);
  }
  r = wait_for_job(dir, 0.0);
  EXPECT_EQ(r.pending, 0);
  EXPECT_EQ(r.failed, 1);
  EXPECT_TRUE(r.text.empty());
}

}  // namespace
