#include "weft/farm/collect.hpp"

#include "weft/core/atomic_file.hpp"
#include "weft/core/error.hpp"
#include "weft/farm/job_statuses.hpp"

namespace weft::farm {

CollectOutcome collect_job(const std::string& dir, const std::function<void(const std::string&)>& on_summary) {
  CollectOutcome outcome;
  const Job job = read_job(dir);
  outcome.dir = job.dir;
  std::vector<TaskStatus> statuses = job_statuses(job);
  statuses.pop_back();  // the collect step itself, running now
  const Summary summary = summarize(job, statuses);
  write_file_atomically(job.dir + "/summary.csv", to_csv(summary.table));
  outcome.text = to_text(summary.table);
  for (const std::string& note : summary.notes) outcome.text += note + "\n";
  write_file_atomically(job.dir + "/summary.txt", outcome.text);
  outcome.is_complete = summary.is_complete;
  outcome.exit_code = summary.is_complete ? 0 : int(ExitCode::kSimulationFailed);
  if (on_summary) on_summary(outcome.text);
  if (job.kind == Kind::kStudy) {
    outcome.study = collect_study(job.collect.info.value("study", job.dir));
    if (!outcome.study->is_complete && outcome.exit_code == 0) outcome.exit_code = int(ExitCode::kSimulationFailed);
  }
  return outcome;
}

}  // namespace weft::farm
