#pragma once
// Child processes of the farm: tasks' steps, `weft farm task` under the local scheduler, sbatch and squeue.
#include <sys/types.h>

#include <string>
#include <utility>
#include <vector>

#include "weft/core/host.hpp"

namespace weft::farm {

/// What a finished command printed and returned.
struct Captured {
  int exit_code = -1;  ///< exit status, or 128 + N when killed by signal N
  std::string output;  ///< stdout and stderr together
};

/// Runs `argv` (argv[0] looked up in PATH) and waits for it. IoError "cannot run 'sbatch': ..." when it cannot start.
Captured run_captured(const std::vector<std::string>& argv);

/// Starts `argv` (argv[0] a path) with stdout and stderr appended to `log` (/dev/null when empty), in `cwd` (the
/// current directory when empty). IoError naming the program when it cannot start.
pid_t spawn_logged(const std::vector<std::string>& argv, const std::string& log, const std::string& cwd);

/// Waits for `pid` (retrying when a signal interrupts) and returns its exit code, 128 + N for signal N.
int wait_exit_code(pid_t pid);

/// Waits for any child process (retrying when a signal interrupts); returns its pid and exit code as above.
std::pair<pid_t, int> wait_any_child();

/// The exit code of a waitpid() status: the exit status, or 128 + N for signal N.
int exit_code_of(int status);

/// Whether a process `pid` exists on this machine.
bool is_pid_alive(long pid);

/// `text` quoted for a POSIX shell.
std::string shell_quote(const std::string& text);

}  // namespace weft::farm
