// Child processes: waiting for whichever child ends, with its exit code.
#include "weft/farm/process.hpp"

#include <gtest/gtest.h>

#include <map>

#include "weft/core/error.hpp"

namespace {

using namespace weft::farm;

TEST(FarmProcess, WaitAnyChildGivesEachChildsPidAndExitCode) {
  std::map<pid_t, int> expected;
  expected[spawn_logged({"/bin/sh", "-c", "exit 3"}, "", "")] = 3;
  expected[spawn_logged({"/bin/sh", "-c", "kill -9 $$"}, "", "")] = 128 + 9;
  std::map<pid_t, int> seen;
  for (int k = 0; k < 2; ++k) {
    const auto [pid, exit_code] = wait_any_child();
    seen[pid] = exit_code;
  }
  EXPECT_EQ(seen, expected);
  EXPECT_THROW(wait_any_child(), weft::IoError);  // no child left: ECHILD
}

}  // namespace
