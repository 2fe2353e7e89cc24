// The study's collect step without simulating: its errors on bad folders, a run's log, and the printed table.
#include "weft/farm/study_collect.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "../support/files_and_tolerances.hpp"
#include "weft/core/error.hpp"

namespace {

using namespace weft::farm;

std::string error_of(const std::string& dir, const std::vector<int>* exit_codes = nullptr) {
  try {
    collect_study(dir, exit_codes);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(StudyCollect, AFolderWithoutAStudyManifestSaysWhatToRunFirst) {
  const std::string dir = weft::test_support::fresh_temp_dir("weft_farm_tests");
  EXPECT_THROW(collect_study(dir), weft::IoError);
  EXPECT_NE(error_of(dir).find("(run weft study --prepare)"), std::string::npos) << error_of(dir);
  weft::test_support::write_file(dir + "/study.json", "{\"kind\": \"wedge\"}\n");
  EXPECT_THROW(collect_study(dir), weft::InputError);
  EXPECT_EQ(error_of(dir), dir + "/study.json: not a study manifest");
}

TEST(StudyCollect, AFailedReferenceRunIsASimulationErrorNamingItsLog) {
  const std::string dir = weft::test_support::fresh_temp_dir("weft_farm_tests");
  weft::test_support::write_file(dir + "/study.json", R"({"kind": "study", "format": 1, "scene": "/s/a.json",
    "levels": 1, "frames": null, "runs": [{"name": "reference_dt_4", "integrator": "bridson2003", "dt_max": 0.001,
    "cg_tolerance": 1e-6, "is_reference": true, "nudge": 0.0, "scene": "runs/reference_dt_4.json",
    "output": "runs/reference_dt_4"}]})");
  const std::vector<int> exit_codes = {1};
  EXPECT_THROW(collect_study(dir, &exit_codes), weft::SimulationError);
  EXPECT_EQ(error_of(dir, &exit_codes), "the reference run failed (exit 1); see " + dir + "/runs/reference_dt_4.log");
}

TEST(StudyCollect, ReadsWallTimeSubstepsAndTheWorstFrameOfARunLog) {
  const std::string dir = weft::test_support::fresh_temp_dir("weft_farm_tests");
  weft::test_support::write_file(dir + "/run.json", R"({"totals": {"wall_seconds": 2.5, "substeps": 40},
    "frames": [{"penetrating_vertices": 3, "self_intersections": 0},
               {"penetrating_vertices": 1, "self_intersections": 7}]})");
  StudyResult r;
  read_run_log(dir + "/run.json", r);
  EXPECT_DOUBLE_EQ(r.wall_seconds, 2.5);  // read as written: exact
  EXPECT_EQ(r.substeps, 40);
  EXPECT_EQ(r.max_penetrating, 3);
  EXPECT_EQ(r.max_self_intersections, 7);
  StudyResult missing;
  read_run_log(dir + "/none.json", missing);
  EXPECT_EQ(missing.substeps, 0);
  EXPECT_EQ(missing.max_self_intersections, -1);
}

TEST(StudyCollect, TheTableMarksTheReferenceTheNudgeAndTheFrontAndNamesTheHorizon) {
  StudyReport report;
  report.dir = "study/x";
  report.results.resize(3);
  report.results[0].run.name = "dt";
  report.results[0].is_pareto = true;
  report.results[1].run.name = "dt_nudged_1nm";
  report.results[1].run.nudge = kStudyNudge;
  report.results[2].run.name = "reference_dt_4";
  report.results[2].run.is_reference = true;
  report.floor = 0.01;  // 1% of the diagonal: above the 0.5% that earns the note
  report.horizon = 12;
  std::string t = study_table(report);
  EXPECT_EQ(t.rfind("\nrun ", 0), 0u) << t;
  EXPECT_NE(t.find("yes\n"), std::string::npos) << t;
  EXPECT_NE(t.find("nudge\n"), std::string::npos) << t;
  EXPECT_NE(t.find("ref\n"), std::string::npos) << t;
  EXPECT_NE(t.find("by 1% of the diagonal (max): the scene amplifies small changes"), std::string::npos) << t;
  EXPECT_NE(t.find("predictable horizon: frame 12 (the nudge has grown 10000x by the next)"), std::string::npos) << t;
  EXPECT_NE(t.find("\nwrote study/x/study.csv and study/x/study.svg\n"), std::string::npos) << t;
  report.floor = 0.001;
  report.horizon = std::numeric_limits<int>::max();
  t = study_table(report);
  EXPECT_EQ(t.find("amplifies"), std::string::npos) << t;
  EXPECT_NE(t.find("predictable horizon: the whole shot"), std::string::npos) << t;
}

}  // namespace
