// Submitting work as a library call: what WORK is read as, the errors before anything is written, and a
// resubmit with nothing failed.
#include "weft/farm/submit.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "../support/files_and_tolerances.hpp"
#include "weft/core/error.hpp"
#include "weft/farm/build_job.hpp"

namespace {

using namespace weft::farm;

std::string error_of(const SubmitRequest& request) {
  try {
    submit_work(request);
  } catch (const weft::InputError& e) {
    return e.what();
  }
  return "";
}

TEST(FarmSubmit, WorkThatIsNoJobIsABadInputAndWritesNothing) {
  const std::string dir = weft::test_support::fresh_temp_dir("weft_farm_tests");
  SubmitRequest r;
  r.scheduler = "local";
  r.weft = "/bin/weft";
  r.output_dir = dir + "/out";
  r.work = dir + "/scene.json";
  weft::test_support::write_file(r.work, "{\"cloths\": []}\n");
  EXPECT_EQ(error_of(r), r.work + ": a scene; give --chunks K to farm it as a shot in K frame chunks");
  r.work = dir + "/other.json";
  weft::test_support::write_file(r.work, "{\"x\": 1}\n");
  EXPECT_NE(error_of(r).find(": expected a wedge manifest (weft wedge), a study manifest"), std::string::npos);
  r.scheduler = "pbs";
  EXPECT_EQ(error_of(r), "--scheduler: expected 'slurm' or 'local', got 'pbs'");
  EXPECT_FALSE(std::filesystem::exists(dir + "/out"));
}

TEST(FarmSubmit, ResubmitWithNothingFailedRunsNothing) {
  const std::string dir = weft::test_support::fresh_temp_dir("weft_farm_tests");
  WedgeManifest m;
  m.variants.push_back({"v0", "/s/v0.json", {}});
  Job job = wedge_job(m, {"/bin/weft", dir, dir + "/wedge.json"});
  job.scheduler = "local";
  write_job(job);
  TaskStatus s;
  s.id = "v0";
  s.state = State::kDone;
  s.exit_code = 0;
  write_status(dir, s);
  SubmitEvents events;
  bool is_told = false;
  events.on_chosen = [&](const std::vector<std::string>&) { is_told = true; };
  const SubmitOutcome outcome = resubmit_failed(dir, SubmitRequest{}, events);
  EXPECT_TRUE(outcome.ids.empty());
  EXPECT_FALSE(is_told);
  EXPECT_FALSE(outcome.is_local);
  EXPECT_EQ(outcome.job.dir, dir);
}

}  // namespace
