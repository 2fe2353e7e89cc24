// `weft ccd` end to end: the table, exit 0 with nothing missed, 3 for an unreadable file, 2 for bad usage.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cli_util.hpp"

namespace {

namespace fs = std::filesystem;
using weft::app::test::Result;
using weft::app::test::run_weft;
using weft::app::test::temp_dir;
using weft::app::test::write;

fs::path sample_queries() {
  return fs::path(WEFT_SOURCE_DIR) / ".." / "shared" / "validation" / "ccd" / "sample-queries";
}

TEST(CcdCli, SampleFilePrintsTheTableAndExitsZero) {
  const fs::path file = sample_queries() / "unit-tests" / "vertex-face" / "data_0_0.csv";
  if (!fs::exists(file)) GTEST_SKIP() << "validation data missing: " << file.string();
  const Result r = run_weft("ccd " + file.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  for (const char* heading : {"queries", "true", "missed", "false alarms", "us/query"})
    EXPECT_NE(r.output.find(heading), std::string::npos) << heading << " in " << r.output;
  // 125 queries, 35 colliding, none missed, none reported falsely (tests/collide measures every file).
  EXPECT_NE(r.output.find("vf        125     35       0             0"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("total"), std::string::npos) << r.output;
}

TEST(CcdCli, MissingFileExitsThree) {
  const Result r = run_weft("ccd " + (temp_dir() / "vertex-face" / "none.csv").string());
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("none.csv: cannot open"), std::string::npos) << r.output;
  EXPECT_EQ(run_weft("ccd " + (temp_dir() / "unnamed.csv").string()).exit_code, 3);  // before its kind is asked
}

TEST(CcdCli, MissedCollisionExitsOne) {
  // A truth column that claims contact for a vertex 1 m from its triangle at rest: "missed", exit 1.
  std::string rows;
  for (int copy = 0; copy < 2; ++copy) rows += "0,1,0,1,1,1,1\n0,1,0,1,0,1,1\n1,1,0,1,0,1,1\n0,1,1,1,0,1,1\n";
  const fs::path file = write(temp_dir() / "vf.csv", rows);
  const Result r = run_weft("ccd " + file.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("missed: " + file.string() + ": query 0 (rows 1-8)"), std::string::npos) << r.output;
}

TEST(CcdCli, BadUsageExitsTwo) {
  EXPECT_EQ(run_weft("ccd").exit_code, 2);  // no files
  const fs::path dir = temp_dir();
  const fs::path unnamed = write(dir / "queries.csv", "1,1,0,1,0,1,0\n");
  const Result r = run_weft("ccd " + unnamed.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("pass --kind vf or --kind ee"), std::string::npos) << r.output;
}

}  // namespace
