#pragma once
// The subcommands of the weft CLI. Each returns the process exit code (README.md, "Exit codes").
#include <string>

namespace weft::app {

struct RunArgs {
  std::string scene;
  std::string output_dir;  ///< empty: the scene's output.dir
  std::string frames;      ///< "A:B" or empty
  int threads = 0;         ///< 0: all cores
  bool is_quiet = false;
};

int run_command(const RunArgs& args);
int check_command(const std::string& scene);

}  // namespace weft::app
