#pragma once
// Per-task status records, DIR/tasks/<id>/status.json, written atomically by the task itself (and as "queued" by
// submit), and how `weft farm status` reads them: a task recorded as running whose process or Slurm job is gone
// was killed.
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "weft/core/host.hpp"
#include "weft/farm/job.hpp"

namespace weft::farm {

enum class State { kQueued, kRunning, kDone, kFailed };

/// "queued", "running", "done", "failed".
std::string state_name(State state);

/// What a task recorded of itself.
struct TaskStatus {
  std::string id;
  State state = State::kQueued;
  int exit_code = -1;         ///< of the failing step (128 + N for signal N), 0 when done, -1 before the end
  std::string reason;         ///< why it failed, or empty
  std::string started;        ///< UTC, ISO 8601; empty before it starts
  std::string ended;          ///< likewise
  double wall_seconds = 0.0;  ///< from start to end
  std::string host;           ///< where it runs or ran
  long pid = 0;               ///< of the `weft farm task` process; while queued locally, of the scheduler
  std::string slurm_job;      ///< "<array job>_<index>" or "<job>" under Slurm, else empty
  std::string log;            ///< DIR/tasks/<id>/log.txt
};

/// DIR/tasks/<id>/status.json.
std::string status_path(const std::string& dir, const std::string& id);
/// DIR/tasks/<id>/log.txt.
std::string log_path(const std::string& dir, const std::string& id);

/// Writes the status atomically (temporary file, then rename), creating the task folder.
void write_status(const std::string& dir, const TaskStatus& status);
/// The recorded status, or nullopt when there is none or it cannot be read.
std::optional<TaskStatus> read_status(const std::string& dir, const std::string& id);

/// What is known of the processes and jobs that statuses name.
struct Liveness {
  std::string host;  ///< this machine
  /// whether process `pid` exists on this machine
  bool (*is_pid_alive)(long pid) = nullptr;
  /// ids ("123", "123_4") of the jobs Slurm still lists, or nullopt when Slurm was not asked
  std::optional<std::set<std::string>> slurm_jobs;
};

/// The status as reported: `recorded`, except that a task queued or running under a Slurm job that Slurm no
/// longer lists, running in a process of this host that no longer exists, or queued for a local scheduler of this
/// host that no longer exists, is failed ("killed ...", "never ran ..."). `job_id` is
/// the Slurm job the task was submitted as (from slurm.json), used when the status names none.
TaskStatus reported_status(const TaskStatus& recorded, const std::string& job_id, const Liveness& live);

/// The last `lines` lines of a text file (empty when it cannot be read).
std::string tail_of_file(const std::string& path, int lines);

}  // namespace weft::farm
