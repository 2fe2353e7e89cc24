#pragma once
// Running the weft binary from tests, with a fresh folder per test.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "../support/files_and_tolerances.hpp"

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

// A fresh folder for the running test (suite and name: two suites may hold a test of the same name).
inline fs::path temp_dir() { return test_support::fresh_temp_dir("weft_cli_tests"); }

inline fs::path write(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

}  // namespace weft::app::test
