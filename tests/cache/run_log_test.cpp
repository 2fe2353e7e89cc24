#include "weft/cache/run_log.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "temp_dir.hpp"
#include "weft/core/check.hpp"
#include "weft/core/error.hpp"

namespace weft::cache {
namespace {

namespace fs = std::filesystem;
using testing::read_all;

std::uint64_t bits(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

FrameRecord record(int frame, double wall_seconds, int substeps, double min_distance) {
  FrameRecord r;
  r.frame = frame;
  r.time = (frame - 1) / 24.0;
  r.wall_seconds = wall_seconds;
  r.substeps = substeps;
  r.min_obstacle_distance = min_distance;
  r.penetrating_vertices = frame - 1;
  r.max_strain = 0.1 + 0.2;  // 0.30000000000000004: needs all 17 digits to survive
  return r;
}

TEST(RunLog, WritesFramesAndRunningTotalsBeforeFinish) {
  const std::string path = testing::fresh_temp_dir() + "/run.json";
  RunLog log(path);
  EXPECT_FALSE(fs::exists(path));
  log.add_frame(record(1, 0.5, 10, 0.002));
  log.add_frame(record(2, 0.25, 12, std::nan("")));
  EXPECT_EQ(log.frames().size(), 2u);
  EXPECT_EQ(read_all(path),
            "{\n"
            "  \"frames\": [\n"
            "    {\n"
            "      \"frame\": 1,\n"
            "      \"time\": 0.0,\n"
            "      \"wall_seconds\": 0.5,\n"
            "      \"substeps\": 10,\n"
            "      \"min_obstacle_distance\": 0.002,\n"
            "      \"penetrating_vertices\": 0,\n"
            "      \"max_strain\": 0.30000000000000004\n"
            "    },\n"
            "    {\n"
            "      \"frame\": 2,\n"
            "      \"time\": 0.041666666666666664,\n"
            "      \"wall_seconds\": 0.25,\n"
            "      \"substeps\": 12,\n"
            "      \"min_obstacle_distance\": null,\n"
            "      \"penetrating_vertices\": 1,\n"
            "      \"max_strain\": 0.30000000000000004\n"
            "    }\n"
            "  ],\n"
            "  \"totals\": {\n"
            "    \"wall_seconds\": 0.75,\n"
            "    \"substeps\": 22,\n"
            "    \"exit_code\": null\n"
            "  }\n"
            "}\n");
}

TEST(RunLog, FinishWritesTheGivenTotals) {
  const std::string path = testing::fresh_temp_dir() + "/run.json";
  RunLog log(path);
  log.add_frame(record(1, 0.5, 10, -0.001));
  log.finish(RunTotals{2.5, 10, 4});
  const nlohmann::json j = nlohmann::json::parse(read_all(path));
  EXPECT_EQ(j["frames"].size(), 1u);
  EXPECT_EQ(bits(j["frames"][0]["min_obstacle_distance"].get<double>()), bits(-0.001));
  EXPECT_EQ(bits(j["totals"]["wall_seconds"].get<double>()), bits(2.5));
  EXPECT_EQ(j["totals"]["substeps"].get<long long>(), 10);
  EXPECT_EQ(j["totals"]["exit_code"].get<int>(), 4);
  EXPECT_THROW(log.add_frame(record(2, 0.5, 10, 0.0)), InternalError);  // no frames after the totals
}

TEST(RunLog, DoublesRoundTripExactly) {
  // nlohmann writes the shortest decimal that reads back to the same double (tolerance 0).
  const std::string path = testing::fresh_temp_dir() + "/run.json";
  RunLog log(path);
  FrameRecord r = record(1, 1.0 / 3.0, 1, std::exp(-20.0));
  r.time = 1e-310;  // subnormal
  log.add_frame(r);
  const nlohmann::json frame = nlohmann::json::parse(read_all(path))["frames"][0];
  EXPECT_EQ(bits(frame["wall_seconds"].get<double>()), bits(1.0 / 3.0));
  EXPECT_EQ(bits(frame["min_obstacle_distance"].get<double>()), bits(std::exp(-20.0)));
  EXPECT_EQ(bits(frame["time"].get<double>()), bits(1e-310));
  EXPECT_EQ(bits(frame["max_strain"].get<double>()), bits(0.1 + 0.2));
}

TEST(RunLog, ExtraFieldsFollowTheStandardOnes) {
  const std::string path = testing::fresh_temp_dir() + "/run.json";
  RunLog log(path);
  FrameRecord r = record(1, 0.5, 10, 0.002);
  r.extra["cg_iterations"] = 37;
  r.extra["dt_min"] = 1e-4;
  log.add_frame(r);
  const nlohmann::ordered_json frame = nlohmann::ordered_json::parse(read_all(path))["frames"][0];
  std::vector<std::string> keys;
  for (const auto& [key, value] : frame.items()) keys.push_back(key);
  EXPECT_EQ(keys, (std::vector<std::string>{"frame", "time", "wall_seconds", "substeps", "min_obstacle_distance",
                                            "penetrating_vertices", "max_strain", "cg_iterations", "dt_min"}));
  EXPECT_EQ(frame["cg_iterations"].get<int>(), 37);

  FrameRecord clash = record(2, 0.5, 10, 0.002);
  clash.extra["substeps"] = 3;  // would silently replace a standard field
  EXPECT_THROW(log.add_frame(clash), InternalError);
}

TEST(RunLog, RewritesByRenameAndLeavesNoTemporaryFile) {
  const std::string path = testing::fresh_temp_dir() + "/run.json";
  RunLog log(path);
  log.add_frame(record(1, 0.5, 10, 0.002));
  struct stat before {};
  ASSERT_EQ(::stat(path.c_str(), &before), 0);
  log.add_frame(record(2, 0.5, 10, 0.002));
  struct stat after {};
  ASSERT_EQ(::stat(path.c_str(), &after), 0);
  // A new inode: the file was replaced whole by rename(), not rewritten in place where a reader could see half.
  EXPECT_NE(before.st_ino, after.st_ino);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  EXPECT_EQ(nlohmann::json::parse(read_all(path))["frames"].size(), 2u);
}

TEST(RunLog, FailedRewriteKeepsThePreviousFile) {
  const std::string path = testing::fresh_temp_dir() + "/run.json";
  RunLog log(path);
  log.add_frame(record(1, 0.5, 10, 0.002));
  const std::string previous = read_all(path);
  fs::create_directory(path + ".tmp");  // the temporary file cannot be created
  try {
    log.add_frame(record(2, 0.5, 10, 0.002));
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write '" + path + ".tmp': Is a directory");
  }
  EXPECT_EQ(read_all(path), previous);
}

}  // namespace
}  // namespace weft::cache
