#include "weft/farm/job_statuses.hpp"

#include "weft/core/error.hpp"
#include "weft/farm/process.hpp"
#include "weft/farm/slurm.hpp"

namespace weft::farm {

std::optional<std::set<std::string>> slurm_jobs() {
  try {
    const Captured r = run_captured({"squeue", "--noheader", "--array", "--format=%i"});
    if (r.exit_code != 0) return std::nullopt;
    return parse_squeue_ids(r.output);
  } catch (const IoError&) {
    return std::nullopt;
  }
}

std::vector<TaskStatus> job_statuses(const Job& job, bool* is_slurm_asked) {
  const SlurmRecord record = read_slurm_record(job.dir);
  Liveness live;
  live.host = host_name();
  live.is_pid_alive = is_pid_alive;
  if (!record.jobs.empty()) live.slurm_jobs = slurm_jobs();
  if (is_slurm_asked) *is_slurm_asked = record.jobs.empty() || live.slurm_jobs.has_value();
  std::vector<TaskStatus> all;
  std::vector<const Task*> tasks;
  for (const Task& t : job.tasks) tasks.push_back(&t);
  tasks.push_back(&job.collect);
  for (const Task* t : tasks) {
    TaskStatus recorded;
    recorded.id = t->id;
    recorded.log = log_path(job.dir, t->id);
    if (const auto s = read_status(job.dir, t->id)) recorded = *s;
    const auto job_id = record.jobs.find(t->id);
    all.push_back(reported_status(recorded, job_id == record.jobs.end() ? "" : job_id->second, live));
  }
  return all;
}

}  // namespace weft::farm
