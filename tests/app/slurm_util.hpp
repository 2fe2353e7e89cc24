#pragma once
// The Slurm tests' shared part: what scripts/slurm-local.sh's cluster logged, shown when a test fails.
#include <gtest/gtest.h>

#include <iostream>
#include <string>

#include "cli_util.hpp"

namespace weft::app::test {

/// The last lines of the daemons' logs and jobcomp.log of the cluster in `state_dir` (`slurm-local.sh logs`).
inline std::string cluster_logs(const std::string& state_dir) {
  return run_shell(std::string(WEFT_SOURCE_DIR) + "/scripts/slurm-local.sh logs " + state_dir + " 100").output;
}

/// Prints cluster_logs to stderr when the running test has failed, for the reason the cluster gave.
inline void print_cluster_logs_on_failure(const std::string& state_dir) {
  if (::testing::Test::HasFailure())
    std::cerr << "The test failed; the Slurm cluster's logs:\n" << cluster_logs(state_dir) << std::flush;
}

}  // namespace weft::app::test
