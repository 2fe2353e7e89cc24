#pragma once
// Files for the cache tests: a fresh, empty folder per test under ::testing::TempDir(), and reading a file back.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "../support/files_and_tolerances.hpp"

namespace weft::cache::testing {

/// an empty folder named after the running test, e.g. TempDir()/weft_cache/RunLog.WritesTotals
inline std::string fresh_temp_dir() { return test_support::fresh_temp_dir("weft_cache"); }

/// the whole content of the file at `path`, bytes as written
inline std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace weft::cache::testing
