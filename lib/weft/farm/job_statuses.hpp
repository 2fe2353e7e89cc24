#pragma once
// Every task's status as `weft farm status`, `wait`, `resubmit` and `collect` see it: as recorded, with a task
// whose process or Slurm job is gone reported as failed.
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "weft/farm/job.hpp"
#include "weft/farm/status.hpp"

namespace weft::farm {

/// The Slurm jobs still listed by squeue, or nullopt when squeue cannot be asked.
std::optional<std::set<std::string>> slurm_jobs();

/// Every task's status as reported (a killed one as failed), the collect step last. `is_slurm_asked`, when given,
/// says whether the states of Slurm tasks are squeue's (false: as the tasks recorded them).
std::vector<TaskStatus> job_statuses(const Job& job, bool* is_slurm_asked = nullptr);

}  // namespace weft::farm
