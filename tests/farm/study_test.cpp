// The study's ladder, Pareto front and outputs, on made-up results.
#include "weft/farm/study.hpp"

#include <gtest/gtest.h>

#include "weft/farm/study_plot.hpp"

namespace weft::farm {
namespace {

TEST(Study, LadderHalvesDtAndToleranceAndEndsWithAFinerReference) {
  const std::vector<StudyRun> l = study_ladder(0.004, 1e-5, 3);
  ASSERT_EQ(l.size(), 4u);
  EXPECT_EQ(l[0].name, "dt");
  EXPECT_EQ(l[2].name, "dt_4");
  EXPECT_DOUBLE_EQ(l[2].dt_max, 0.001);  // powers of two: exact
  EXPECT_DOUBLE_EQ(l[2].cg_tolerance, 2.5e-6);
  EXPECT_TRUE(l[3].is_reference);
  EXPECT_DOUBLE_EQ(l[3].dt_max, 0.004 / 16);  // two halvings past the last rung
}

TEST(Study, ParetoFrontKeepsRunsNoOtherBeatsInTimeAndError) {
  std::vector<StudyResult> r(5);
  const double time[] = {1, 2, 3, 4, 10}, error[] = {5, 2, 3, 1, 0};
  for (int k = 0; k < 5; ++k) {
    r[k].run.name = "r" + std::to_string(k);
    r[k].wall_seconds = time[k];
    r[k].max_deviation = error[k];
    r[k].max_relative = error[k] / 10.0;  // the plot shows relative deviations
  }
  r[4].run.is_reference = true;
  mark_pareto(r);
  EXPECT_TRUE(r[0].is_pareto);  // fastest
  EXPECT_TRUE(r[1].is_pareto);
  EXPECT_FALSE(r[2].is_pareto);  // slower and worse than r1
  EXPECT_TRUE(r[3].is_pareto);   // most accurate
  EXPECT_FALSE(r[4].is_pareto);  // the reference is not a candidate
  const std::string csv = study_csv(r);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 6);  // header + 5 rows
  const std::string svg = study_svg(r, "t");
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("<polyline"), std::string::npos);  // the front is drawn
}

TEST(Study, ErrorsFoldOverFramesAndANonFiniteFrameIsInfinite) {
  cache::CacheDiff d;
  d.frames.resize(2);
  d.frames[0].max_deviation = 0.003, d.frames[0].rms_deviation = 0.001, d.frames[0].diagonal = 2.0;
  d.frames[0].max_relative = 0.0015;
  d.frames[1].max_deviation = 0.001, d.frames[1].rms_deviation = 0.002, d.frames[1].diagonal = 2.0;
  d.frames[1].max_relative = 0.0005;
  StudyResult r;
  add_errors(d, r);
  EXPECT_DOUBLE_EQ(r.max_deviation, 0.003);
  EXPECT_DOUBLE_EQ(r.max_relative, 0.0015);
  EXPECT_NEAR(r.rms_deviation, std::sqrt((1e-6 + 4e-6) / 2), 1e-15);  // round-off of a 2-term mean
  EXPECT_NEAR(r.rms_relative, r.rms_deviation / 2.0, 1e-15);
  d.frames[1].non_finite = 1;
  add_errors(d, r);
  EXPECT_TRUE(std::isinf(r.max_deviation));
}

// A twin that stays within 1e4 nudges for frames 1-3 and leaves at frame 4 (as a drape's first fold does).
cache::CacheDiff twin_leaving_at_frame_4() {
  cache::CacheDiff d;
  const double deviation[] = {1e-9, 4e-6, 9e-6, 2e-4, 5e-2};  // m; 4 um is the CG-tolerance noise seen in free fall
  for (int k = 0; k < 5; ++k) {
    cache::FrameDiff f;
    f.frame = k + 1;
    f.max_deviation = deviation[k];
    d.frames.push_back(f);
  }
  return d;
}

TEST(Study, PredictableHorizonEndsBeforeTheNudgeHasGrownTenThousandfold) {
  cache::CacheDiff d = twin_leaving_at_frame_4();
  EXPECT_EQ(predictable_horizon(d, 1e-9), 3);
  EXPECT_EQ(predictable_horizon(d, 1e-5), 5);  // a nudge 1e4 times larger: never left, the whole shot
  d.frames[0].max_deviation = NAN;             // a non-finite first frame: nothing is predictable
  EXPECT_EQ(predictable_horizon(d, 1e-9), 0);
}

TEST(Study, PredictableErrorsCountOnlyFramesUpToTheHorizon) {
  cache::CacheDiff d;
  for (int k = 0; k < 3; ++k) {
    cache::FrameDiff f;
    f.frame = 10 + k;
    f.max_deviation = 0.001 * (k + 1), f.diagonal = 2.0, f.max_relative = f.max_deviation / 2.0;
    d.frames.push_back(f);
  }
  StudyResult r;
  add_errors(d, r, 11);
  EXPECT_DOUBLE_EQ(r.max_deviation, 0.003);
  EXPECT_DOUBLE_EQ(r.max_deviation_predictable, 0.002);  // frames 10 and 11
  EXPECT_DOUBLE_EQ(r.max_relative_predictable, 0.001);
  add_errors(d, r);  // no horizon: the whole shot
  EXPECT_DOUBLE_EQ(r.max_deviation_predictable, 0.003);
  std::vector<StudyResult> rows(1, r);
  rows[0].max_relative = 0.0015;
  rows[0].wall_seconds = 1.0;
  EXPECT_NE(study_csv(rows, 11).find(",11,3.000000e-03,1.500000e-03\n"), std::string::npos);
  rows.push_back(rows[0]);
  rows[1].wall_seconds = 2.0;
  EXPECT_NE(study_svg(rows, "t", 0.0, 11).find("hollow: frames to 11"), std::string::npos);
  EXPECT_EQ(study_svg(rows, "t").find("hollow"), std::string::npos);  // whole shot predictable: one series
}

}  // namespace
}  // namespace weft::farm
