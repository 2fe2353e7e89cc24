#pragma once
// `weft farm submit WORK`, `weft regress SUITE` and `weft farm resubmit DIR --failed`: a job written to its farm
// folder and run by the local scheduler or submitted to Slurm.
#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "weft/farm/job.hpp"
#include "weft/farm/slurm.hpp"
#include "weft/farm/status.hpp"

namespace weft::farm {

/// What to submit and how.
struct SubmitRequest {
  std::string work;            ///< wedge.json, study.json, a suite, or a scene with `chunks`
  std::string scheduler;       ///< "slurm" or "local"
  std::string output_dir;      ///< the farm folder; empty: the manifest's folder, or farm/<stem> (regress/<stem>)
  int jobs = 0;                ///< local: processes at a time (at least 1); slurm: the array throttle (0: none)
  int chunks = 0;              ///< a scene in this many frame chunks
  SlurmOptions slurm;          ///< sbatch options (its `jobs` is set from `jobs`)
  std::string weft;            ///< the weft binary the tasks run, absolute
  bool is_suite_only = false;  ///< `weft regress`: WORK must be a regression suite
};

/// What the run or the submission tells as it goes.
struct SubmitEvents {
  /// resubmit: the tasks chosen, before anything runs (not called when there are none).
  std::function<void(const std::vector<std::string>& ids)> on_chosen;
  /// local: before the first task starts, with the number of tasks and how many run at a time.
  std::function<void(const Job& job, std::size_t tasks, int jobs)> on_local_start;
  /// local: each task's final status, the collect step's last.
  std::function<void(const TaskStatus& status)> on_task_end;
};

/// What a submission did.
struct SubmitOutcome {
  Job job;
  std::vector<std::string> ids;  ///< the tasks run or submitted (empty: a resubmit found nothing failed)
  bool is_local = false;
  bool is_done = true;                 ///< local: every task and the collect step are done
  std::optional<std::string> summary;  ///< local: DIR/summary.txt after the run, when there is one
  SlurmRecord record;                  ///< slurm: the jobs and sbatch commands of this submission
};

/// The job of WORK: a chunked shot, a wedge or study manifest, or a regression suite. Everything is checked
/// (scenes load, golden caches exist) before anything is written. InputError naming WORK otherwise.
Job job_of_work(const SubmitRequest& request);

/// Writes DIR/farm.json for the job of WORK and runs it here or submits it to Slurm. When an sbatch fails, what was
/// submitted is cancelled, and nothing that claims a submission is left (no folder this call made), then IoError.
SubmitOutcome submit_work(const SubmitRequest& request, const SubmitEvents& events = {});

/// Runs or submits again the failed tasks of DIR (and, for a shot, the chunks after the first failed one) with
/// the job's scheduler; `request` gives its jobs and Slurm options. Waiting Slurm jobs of those tasks are
/// cancelled first.
SubmitOutcome resubmit_failed(const std::string& dir, const SubmitRequest& request, const SubmitEvents& events = {});

}  // namespace weft::farm
