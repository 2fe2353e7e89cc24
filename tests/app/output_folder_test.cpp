// The output folder (issue 25, items 2 and 3): a rerun without --resume starts clean and says what it removed, so a
// leftover checkpoint never truncates the shot; --resume refuses a checkpoint ahead of the outputs it would keep;
// one run at a time holds DIR/weft.lock, a second one is refused with exit 3 naming the holder, a stale lock is
// taken over with a message, and the lock goes when the run ends.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>

#include "cli_util.hpp"
#include "weft/cache/hdf5_reader.hpp"

namespace {

namespace fs = std::filesystem;
using weft::app::test::kSmallDrape;
using weft::app::test::read;
using weft::app::test::run_weft_within;
using weft::app::test::temp_dir;
using weft::app::test::write;

// kSmallDrape with OBJ frames too, `end` frames long.
std::string drape(int end, const std::string& output = R"({"obj": true})") {
  std::string s = kSmallDrape;
  const std::string head = R"({"frames": {"end": 8},)";
  EXPECT_EQ(s.rfind(head, 0), 0u);
  return s.replace(0, head.size(), R"({"frames": {"end": )" + std::to_string(end) + R"(}, "output": )" + output + ",");
}

std::string host_name() {
  char buf[256] = {};
  gethostname(buf, sizeof buf - 1);
  return buf;
}

// Runs weft with WEFT_TEST_KILL set (it kills itself there with SIGKILL).
weft::app::test::Result run_killed_at(const std::string& point, const std::string& args) {
  setenv("WEFT_TEST_KILL", point.c_str(), 1);
  const auto r = run_weft_within(120, args);
  unsetenv("WEFT_TEST_KILL");
  return r;
}

TEST(OutputFolder, ARerunWithoutResumeRemovesTheOldCheckpointFirstAndSaysSo) {
  const fs::path dir = temp_dir();
  const fs::path scene = write(dir / "s.json", drape(8)), out = dir / "out", full = dir / "full";
  const std::string args = "run " + scene.string() + " -o " + out.string() + " --threads 1";
  ASSERT_EQ(run_weft_within(120, "run " + scene.string() + " -o " + full.string() + " --quiet").exit_code, 0);
  const auto first = run_weft_within(120, args + " --quiet");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  EXPECT_EQ(first.output.find("starting afresh"), std::string::npos) << first.output;  // a new folder: nothing to say
  // The rerun, killed in its frame 2 after the frame's outputs, before its checkpoint: the finished run's checkpoint
  // (frame 8) used to stay, and --resume "resumed after frame 8" with 0 frames to do over a 2-frame cache. It is
  // removed first, so --resume finds no checkpoint and runs the shot again.
  const auto rerun = run_killed_at("before-checkpoint:2", args + " --quiet");
  ASSERT_EQ(rerun.exit_code, 128 + SIGKILL) << rerun.output;
  EXPECT_NE(rerun.output.find("weft: starting afresh in '" + out.string() +
                              "' (no --resume): removed the earlier run's checkpoint.bin, cache.h5, run.json, "
                              "run.frames.jsonl and 8 OBJ frames\n"),
            std::string::npos)
      << rerun.output;
  EXPECT_FALSE(fs::exists(out / "checkpoint.bin"));
  EXPECT_FALSE(fs::exists(out / "obj" / "sheet.0004.obj"));  // the earlier run's, not written again yet
  const auto resumed = run_weft_within(120, args + " --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_EQ(resumed.output.find("resumed after frame"), std::string::npos) << resumed.output;
  EXPECT_NE(resumed.output.find("removed the earlier run's cache.h5, run.json, run.frames.jsonl and 2 OBJ frames\n"),
            std::string::npos)
      << resumed.output;
  EXPECT_NE(resumed.output.find("done: 8 frames"), std::string::npos) << resumed.output;
  // The SIGKILLed rerun could not remove its lock file: the resumed run takes it over, and says so.
  EXPECT_NE(resumed.output.find("weft: took over the lock file '" + (out / "weft.lock").string() +
                                "' of a run that ended without releasing it (pid "),
            std::string::npos)
      << resumed.output;
  const weft::cache::Hdf5Reader cache((out / "cache.h5").string()), reference((full / "cache.h5").string());
  ASSERT_EQ(cache.frames(), reference.frames());
  for (int k = 0; k < cache.frame_count(); ++k) EXPECT_TRUE(cache.positions(0, k) == reference.positions(0, k)) << k;
  const nlohmann::json log = nlohmann::json::parse(read(out / "run.json"));
  ASSERT_EQ(log["frames"].size(), 8u);
  EXPECT_EQ(log["totals"]["exit_code"].get<int>(), 0);
  EXPECT_FALSE(fs::exists(out / "weft.lock"));
}

TEST(OutputFolder, AResumeRefusesACheckpointAheadOfTheCacheOrTheRunLog) {
  // What a weft that kept the old checkpoint left after a rerun killed in frame 2: a checkpoint at frame 8 over
  // outputs of 2 frames. Resuming it used to say "done: 0 frames" and exit 0 with a 2-frame shot.
  const fs::path dir = temp_dir();
  for (const std::string output : {R"({"hdf5": true})", R"({"hdf5": false, "obj": true})"}) {
    const fs::path scene = write(dir / "s.json", drape(8, output)), full = dir / "full", out = dir / "out";
    fs::remove_all(full);
    fs::remove_all(out);
    ASSERT_EQ(run_weft_within(120, "run " + scene.string() + " -o " + full.string() + " --quiet").exit_code, 0);
    const std::string args = "run " + scene.string() + " -o " + out.string();
    ASSERT_EQ(run_weft_within(120, args + " --frames 1:2 --quiet").exit_code, 0);
    fs::copy_file(full / "checkpoint.bin", out / "checkpoint.bin", fs::copy_options::overwrite_existing);
    const auto r = run_weft_within(120, args + " --resume");
    EXPECT_EQ(r.exit_code, 3) << output << ": " << r.output;
    const std::string what = output.find("false") == std::string::npos ? "cache '" + (out / "cache.h5").string()
                                                                       : "run log '" + (out / "run.json").string();
    EXPECT_NE(r.output.find("weft: error: checkpoint '" + (out / "checkpoint.bin").string() + "' is at frame 8 but " +
                            what + "' ends at frame 2: they are of different runs"),
              std::string::npos)
        << output << ": " << r.output;
    EXPECT_NE(r.output.find("run without --resume to start afresh"), std::string::npos) << r.output;
  }
}

TEST(OutputLock, AHeldLockRefusesTheRunWithExitThreeNamingTheHolder) {
  const fs::path dir = temp_dir();
  const fs::path scene = write(dir / "s.json", drape(2)), out = dir / "out", lock = out / "weft.lock";
  fs::create_directories(out);
  // A run on another node of the farm, as its lock file says, holding the lock.
  write(lock, R"({"pid": 4242, "host": "render-node-7", "started": "2026-12-22T01:00:00Z"})");
  const int fd = open(lock.c_str(), O_RDWR | O_CLOEXEC);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(flock(fd, LOCK_EX | LOCK_NB), 0);
  const auto held = run_weft_within(60, "run " + scene.string() + " -o " + out.string());
  EXPECT_EQ(held.exit_code, 3) << held.output;
  EXPECT_NE(held.output.find("weft: error: output folder '" + out.string() +
                             "' is in use by another weft run (pid 4242 on host render-node-7, started "
                             "2026-12-22T01:00:00Z; lock file '" +
                             lock.string() + "')"),
            std::string::npos)
      << held.output;
  EXPECT_FALSE(fs::exists(out / "run.json"));  // refused before any output
  // Released (that run ended, or its node died): the file names another host, so the run takes it over and says
  // what it cannot know from here.
  close(fd);
  const auto other_host = run_weft_within(60, "run " + scene.string() + " -o " + out.string() + " --quiet");
  EXPECT_EQ(other_host.exit_code, 0) << other_host.output;
  EXPECT_NE(other_host.output.find("weft: took over the lock file '" + lock.string() +
                                   "' left by pid 4242 on host render-node-7, started 2026-12-22T01:00:00Z, which no "
                                   "process holds as seen from " +
                                   host_name() +
                                   "; if that run still goes on render-node-7, this file system does "
                                   "not share locks between hosts: stop one of the two\n"),
            std::string::npos)
      << other_host.output;
  EXPECT_FALSE(fs::exists(lock));  // a run that ends removes its lock
  // A stale file of this host, and one that names no holder.
  write(lock, R"({"pid": 4243, "host": ")" + host_name() + R"(", "started": "2026-12-22T01:00:01Z"})");
  const auto stale = run_weft_within(60, "run " + scene.string() + " -o " + out.string() + " --quiet");
  EXPECT_EQ(stale.exit_code, 0) << stale.output;
  EXPECT_NE(stale.output.find("weft: took over the lock file '" + lock.string() +
                              "' of a run that ended without releasing it (pid 4243 on host " + host_name() +
                              ", started 2026-12-22T01:00:01Z)\n"),
            std::string::npos)
      << stale.output;
  write(lock, "{\"pid\": 42");
  const auto empty = run_weft_within(60, "run " + scene.string() + " -o " + out.string() + " --quiet");
  EXPECT_EQ(empty.exit_code, 0) << empty.output;
  EXPECT_NE(empty.output.find("which names no holder (its run was killed while writing it?)"), std::string::npos)
      << empty.output;
}

TEST(OutputLock, ASecondRunIntoTheFolderOfARunningOneIsRefused) {
  const fs::path dir = temp_dir();
  const fs::path scene = write(dir / "s.json", drape(5000, R"({"hdf5": true})")), out = dir / "out";
  const fs::path other = write(dir / "other.json", drape(3, R"({"hdf5": true})"));
  const std::string log = (dir / "first.log").string();
  const pid_t pid = weft::app::test::spawn_weft({"run", scene.string(), "-o", out.string(), "--quiet"}, log);
  ASSERT_GT(pid, 0);
  // Until the first run holds the lock (at most 60 s on a loaded machine; it takes milliseconds).
  bool is_held = false;
  for (int i = 0; i < 6000 && !is_held; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const nlohmann::json holder = nlohmann::json::parse(read(out / "weft.lock"), nullptr, false);
    is_held = holder.is_object() && holder.value("pid", 0) == pid;
  }
  EXPECT_TRUE(is_held);
  // Another scene into the same folder, while the first runs.
  const auto second = run_weft_within(60, "run " + other.string() + " -o " + out.string());
  kill(pid, SIGTERM);
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  EXPECT_EQ(second.exit_code, 3) << second.output;
  EXPECT_NE(second.output.find("weft: error: output folder '" + out.string() + "' is in use by another weft run (pid " +
                               std::to_string(pid) + " on host " + host_name() + ", started "),
            std::string::npos)
      << second.output;
  // The first run went on undisturbed until SIGTERM, stopped cleanly, and released the folder.
  ASSERT_TRUE(WIFEXITED(status)) << read(log);
  EXPECT_EQ(WEXITSTATUS(status), 5) << read(log);
  EXPECT_FALSE(fs::exists(out / "weft.lock"));
  const nlohmann::json logged = nlohmann::json::parse(read(out / "run.json"));
  EXPECT_EQ(logged["totals"]["exit_code"].get<int>(), 5);
  const weft::cache::Hdf5Reader cache((out / "cache.h5").string());
  EXPECT_EQ(size_t(cache.frame_count()), logged["frames"].size());
}

}  // namespace
