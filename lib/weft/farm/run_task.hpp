#pragma once
// One task, as `weft farm task DIR ID` runs it: its steps one after another, their output appended to
// DIR/tasks/<id>/log.txt, its status.json written atomically when it starts (running) and ends (done or failed).
#include <sys/types.h>

#include <atomic>
#include <functional>
#include <string>

#include "weft/farm/job.hpp"

namespace weft::farm {

struct TaskRunOptions {
  std::string slurm_job;                     ///< the Slurm job running it ("123_4"), or empty
  std::function<void(pid_t)> on_child;       ///< told each step's pid when it starts, and 0 when it ends
  const std::atomic<int>* signal = nullptr;  ///< a stop signal received (set by the caller's handler), or 0
};

/// Runs the task and returns its exit code: 0 when every step exits 0, else the failing step's (128 + N for signal
/// N). A stop signal (forwarded to the step by the caller) fails the task with the step's code (5 for an
/// interrupted `weft run`, whose checkpoint lets a rerun resume), and no later step starts.
int run_task(const Job& job, const Task& task, const TaskRunOptions& options);

/// Runs the task of DIR/farm.json at position `index` (a Slurm array index) or, when `index` < 0, with id `id`, as
/// run_task. InputError when there is no such task.
int run_job_task(const std::string& dir, int index, const std::string& id, const TaskRunOptions& options);

}  // namespace weft::farm
