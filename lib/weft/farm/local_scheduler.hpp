#pragma once
// `--scheduler local`: the job of a farm folder on this machine, N `weft farm task DIR ID` processes at a time,
// each started once the tasks it depends on are done, then the collect step, whatever happened.
#include <functional>
#include <string>
#include <vector>

#include "weft/farm/job.hpp"
#include "weft/farm/status.hpp"

namespace weft::farm {

struct LocalOptions {
  int jobs = 1;                                   ///< tasks at a time
  std::function<void(const TaskStatus&)> on_end;  ///< told each task's final status (the collect step's too)
};

/// Runs the tasks `ids` (a subset of job.tasks, any order; they run in job order as dependencies allow), then
/// collect. A task whose dependency is not done (in this run, or as recorded when it is not part of it) is not
/// run and is recorded as failed. Returns true when every task and the collect step are done.
bool run_local(const Job& job, const std::vector<std::string>& ids, const LocalOptions& options);

}  // namespace weft::farm
