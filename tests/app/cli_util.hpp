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

inline Result run_weft(const std::string& args) {
  Result r;
  const std::string command = std::string(WEFT_BINARY) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  char buf[4096];
  size_t n;
  while ((n = fread(buf, 1, sizeof buf, pipe)) > 0) r.output.append(buf, n);
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// A fresh folder for the running test (suite and name: two suites may hold a test of the same name).
inline fs::path temp_dir() { return test_support::fresh_temp_dir("weft_cli_tests"); }

inline fs::path write(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

}  // namespace weft::app::test
