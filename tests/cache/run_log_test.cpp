#include "weft/cache/run_log.hpp"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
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

TEST(RunLog, RewritesRunJsonLogarithmicallyOftenAndAppendsEveryFrameAsALine) {
  // A 20,000-frame shot rewrote all of run.json after every frame: O(frames) per frame. Now a line per frame, and
  // run.json every frame up to 32, then each time the frames grew by a sixteenth: 32 + about log(2000 / 32) /
  // log(17 / 16) = 100 rewrites for 2000 frames, never more than a sixteenth of the frames behind.
  const std::string path = testing::fresh_temp_dir() + "/run.json";
  RunLog log(path);
  int rewrites = 0;
  struct stat last {};
  for (int f = 1; f <= 2000; ++f) {
    log.add_frame(record(f, 0.5, 10, 0.002));
    struct stat now {};
    ASSERT_EQ(::stat(path.c_str(), &now), 0);
    rewrites += f == 1 || now.st_ino != last.st_ino;  // each rewrite renames a new file over the old one
    last = now;
    if (f == 20 || f == 500 || f == 1999) {
      const size_t written = nlohmann::json::parse(read_all(path))["frames"].size();
      EXPECT_LE(written, size_t(f));
      EXPECT_GE(written, size_t(f - f / 16 - 1)) << "frame " << f;
    }
  }
  EXPECT_GE(rewrites, 90);
  EXPECT_LE(rewrites, 110);
  const std::string lines = read_all(frame_log_path(path));
  EXPECT_EQ(std::count(lines.begin(), lines.end(), '\n'), 2000);
  EXPECT_EQ(lines.substr(0, lines.find('\n')), frame_json(record(1, 0.5, 10, 0.002)).dump());
  log.finish(RunTotals{1000.0, 20000, 0});
  const nlohmann::json j = nlohmann::json::parse(read_all(path));
  EXPECT_EQ(j["frames"].size(), 2000u);
  EXPECT_EQ(j["totals"]["exit_code"].get<int>(), 0);
}

TEST(RunLog, AKilledRunsTornLastLineIsSkippedAndResumeRebuildsBothFiles) {
  const std::string dir = testing::fresh_temp_dir(), path = dir + "/run.json";
  EXPECT_EQ(frame_log_path(path), dir + "/run.frames.jsonl");
  {
    RunLog log(path);
    for (int f = 1; f <= 5; ++f) {
      FrameRecord r = record(f, 0.5, 10, f == 2 ? std::nan("") : 0.002);
      r.extra["cg_iterations"] = 30 + f;
      log.add_frame(r);
    }
  }  // killed: no finish
  std::ofstream(frame_log_path(path), std::ios::app) << R"({"frame": 6, "time": 0.2, "wall_se)";
  const std::vector<FrameRecord> frames = read_logged_frames(path);
  ASSERT_EQ(frames.size(), 5u);
  EXPECT_TRUE(std::isnan(frames[1].min_obstacle_distance));
  EXPECT_EQ(frames[4].extra["cg_iterations"].get<int>(), 35);
  EXPECT_EQ(frame_json(frames[4]).dump(), frame_json([] {
                                            FrameRecord r = record(5, 0.5, 10, 0.002);
                                            r.extra["cg_iterations"] = 35;
                                            return r;
                                          }())
                                              .dump());

  // Resumed after frame 3: both files hold frames 1-3, the torn line and frames 4-5 gone, and go on from there.
  RunLog resumed = RunLog::resume(path, 3);
  ASSERT_EQ(resumed.frames().size(), 3u);
  EXPECT_EQ(nlohmann::json::parse(read_all(path))["frames"].size(), 3u);
  resumed.add_frame(record(4, 0.25, 7, 0.002));
  const std::vector<FrameRecord> after = read_logged_frames(path);
  ASSERT_EQ(after.size(), 4u);
  EXPECT_EQ(after[3].substeps, 7);
  EXPECT_EQ(after[2].extra["cg_iterations"].get<int>(), 33);
  resumed.finish(RunTotals{2.0, 37, 0});
  const nlohmann::json j = nlohmann::json::parse(read_all(path));
  EXPECT_EQ(j["frames"].size(), 4u);
  EXPECT_EQ(j["totals"]["substeps"].get<int>(), 37);
}

TEST(RunLog, ADamagedLineIsAnErrorAndAFolderWithoutLinesIsReadFromRunJson) {
  const std::string dir = testing::fresh_temp_dir(), path = dir + "/run.json";
  {
    RunLog log(path);
    for (int f = 1; f <= 3; ++f) log.add_frame(record(f, 0.5, 10, 0.002));
  }
  std::string lines = read_all(frame_log_path(path));
  lines[lines.find('\n') + 3] = '#';  // line 2, terminated: not a kill's torn line
  std::ofstream(frame_log_path(path), std::ios::binary) << lines;
  try {
    read_logged_frames(path);
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("run log '" + frame_log_path(path) + "' is damaged at line 2: ", 0), 0u)
        << e.what();
  }
  // A folder of a weft before the lines file: run.json's frames.
  fs::remove(frame_log_path(path));
  EXPECT_EQ(read_logged_frames(path).size(), 3u);
  RunLog resumed = RunLog::resume(path, 2);
  EXPECT_EQ(read_logged_frames(path).size(), 2u);  // now from the rebuilt lines file
  EXPECT_TRUE(fs::exists(frame_log_path(path)));
  fs::remove(path);
  fs::remove(frame_log_path(path));
  EXPECT_THROW(RunLog::resume(path, 2), IoError);
}

}  // namespace
}  // namespace weft::cache
