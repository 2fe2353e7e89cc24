#pragma once
// Running the weft binary from tests, with a fresh folder per test.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "../support/files_and_tolerances.hpp"

extern char** environ;

namespace weft::app::test {

namespace fs = std::filesystem;

struct Result {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

// Runs a shell command line, stdout and stderr together.
inline Result run_shell(const std::string& command_line) {
  Result r;
  const std::string command = command_line + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) r.output.append(buf, n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline Result run_weft(const std::string& args) { return run_shell(std::string(WEFT_BINARY) + " " + args); }

/// run_weft under coreutils `timeout`: SIGTERM after `seconds` (weft stops after its step), SIGKILL 10 s later. Exit
/// 124 or 137: the time ran out; 128 + N: weft died of signal N.
inline Result run_weft_within(int seconds, const std::string& args) {
  return run_shell("timeout --kill-after=10 " + std::to_string(seconds) + " " + WEFT_BINARY + " " + args);
}

/// Starts the weft binary with `args` in the background, stderr to the file `log`, stdout to /dev/null; its pid,
/// or -1 when it cannot be started.
inline pid_t spawn_weft(std::vector<std::string> args, const std::string& log) {
  args.insert(args.begin(), WEFT_BINARY);
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  const int error = posix_spawn(&pid, WEFT_BINARY, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return error == 0 ? pid : -1;
}

// A fresh folder for the running test (suite and name: two suites may hold a test of the same name).
inline fs::path temp_dir() { return test_support::fresh_temp_dir("weft_cli_tests"); }

inline fs::path write(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

// The whole text of a file (empty when it cannot be read).
inline std::string read(const fs::path& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// An 8 x 8 sheet falling on a ball for 8 frames: well under a second per run (the farm tests' work).
inline const std::string kSmallDrape = R"({"frames": {"end": 8},
  "cloths": [{"name": "sheet", "mesh": {"grid": {"size": [1, 1], "resolution": [8, 8]}},
              "transform": {"translate": [0, 0.6, 0]}, "material": {"preset": "cotton", "bending_stiffness": 1e-6}}],
  "obstacles": [{"name": "ball", "shape": {"sphere": {"radius": 0.25}}, "transform": {"translate": [0, 0.25, 0]}}]})";

}  // namespace weft::app::test
