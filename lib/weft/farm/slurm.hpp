#pragma once
// `--scheduler slurm`: the job of a farm folder as Slurm batch jobs. Wedges, study runs and suite scenes are one
// job array (`sbatch --array`), a shot's chunks a chain (`--dependency=afterok`), and the collect step a job after
// all of them (`--dependency=afterany`). The job ids go to DIR/slurm.json.
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "weft/farm/job.hpp"

namespace weft::farm {

struct SlurmOptions {
  int jobs = 0;           ///< array tasks at a time (`--array=...%N`); 0: no limit
  std::string partition;  ///< --partition, or empty
  std::string time;       ///< --time, or empty
  std::string mem;        ///< --mem, or empty
};

/// Runs `sbatch` with these arguments (argv[0] is "sbatch") and returns the job id; throws IoError with sbatch's
/// message when it fails.
using Sbatch = std::function<std::string(const std::vector<std::string>& argv)>;

/// What was submitted: the job of each task id (an array task as "<job>_<index>") and every sbatch command.
struct SlurmRecord {
  std::map<std::string, std::string> jobs;               ///< task id (and "collect") -> Slurm job id
  nlohmann::json submissions = nlohmann::json::array();  ///< {"argv": [...], "job_id": "..."} in order
};

/// DIR/slurm/array.sh (maps SLURM_ARRAY_TASK_ID to a task through farm.json) and DIR/slurm/task.sh (runs the task
/// id given as its argument); #SBATCH lines name the job and its output file under DIR/slurm/.
void write_batch_scripts(const Job& job);

/// Submits the tasks `ids` (in job order) and then a collect job depending on all of them. `submitted` is told each
/// job id as soon as sbatch returns it, so that a caller can cancel them when a later sbatch fails.
SlurmRecord submit_to_slurm(const Job& job, const std::vector<std::string>& ids, const SlurmOptions& options,
                            const Sbatch& sbatch, const std::function<void(const std::string&)>& submitted = {});

/// The job id in `sbatch --parsable` output ("123" or "123;cluster"); IoError quoting the output otherwise.
std::string parse_sbatch_job_id(const std::string& output);

/// Job ids of `squeue --noheader --array --format=%i` output, one per line ("123", "123_4").
std::set<std::string> parse_squeue_ids(const std::string& output);

/// DIR/slurm.json: the latest job of each task over all submissions, or an empty record.
SlurmRecord read_slurm_record(const std::string& dir);
/// Merges `record` into DIR/slurm.json (later submissions win) atomically.
void add_slurm_record(const std::string& dir, const SlurmRecord& record);

}  // namespace weft::farm
