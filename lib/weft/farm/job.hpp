#pragma once
// The job description of a farm folder, DIR/farm.json: what `weft farm submit` hands to a scheduler (Slurm or the
// local one). Both read the same file; every task runs as `weft farm task DIR ID`.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace weft::farm {

/// What the many runs are.
enum class Kind {
  kWedge,  ///< the variants of `weft wedge`, one run each
  kStudy,  ///< the runs of `weft study --prepare`
  kSuite,  ///< a regression suite: a run and a `weft diff` against the golden cache per scene
  kShot,   ///< one scene in frame chunks, each resuming from the previous one's checkpoint
};

/// "wedge", "study", "suite", "shot".
std::string kind_name(Kind kind);

/// One unit of scheduled work.
struct Task {
  std::string id;                               ///< [A-Za-z0-9._-], unique; its folder is DIR/tasks/<id>
  std::vector<std::vector<std::string>> steps;  ///< commands run in order (absolute program first); stops at a failure
  std::string cwd;                              ///< working directory of the steps
  std::string output;                           ///< folder of the task's results (cache.h5, run.json, ...)
  std::vector<std::string> depends_on;          ///< ids that must be done first (Slurm: afterok)
  nlohmann::json info = nlohmann::json::object();  ///< what the collect step needs (values, golden cache, frames)
};

/// The job of one farm folder.
struct Job {
  Kind kind = Kind::kWedge;
  std::string dir;                  ///< the farm folder, absolute
  std::string weft;                 ///< the weft binary, absolute
  std::string work;                 ///< the WORK file given to submit, absolute
  std::string scheduler = "local";  ///< "local" or "slurm": what submit used, and resubmit uses again
  std::vector<Task> tasks;          ///< in submission order; a Slurm array index is a position here
  Task collect;                     ///< runs after all tasks, whatever their outcome (Slurm: afterany); id "collect"
};

/// The id of the collect step.
inline constexpr const char* kCollectId = "collect";

nlohmann::json to_json(const Job& job);
/// InputError naming `path` and the key when the content is not a job description.
Job job_from_json(const nlohmann::json& j, const std::string& path);

/// DIR/farm.json.
std::string job_path(const std::string& dir);
/// Writes DIR/farm.json atomically (creating DIR and DIR/tasks).
void write_job(const Job& job);
/// Reads DIR/farm.json: IoError when missing or unreadable, InputError when not a job description.
Job read_job(const std::string& dir);

/// The task `id` (or the collect step); InputError listing the ids when there is none.
const Task& find_task(const Job& job, const std::string& id);

/// `text` as a task id: characters outside [A-Za-z0-9._-] become '_'.
std::string sanitize_id(const std::string& text);

/// Splits frames first..last into `chunks` consecutive ranges of nearly equal length (the longer ones first);
/// InputError when there are fewer frames than chunks.
std::vector<std::pair<int, int>> frame_chunks(int first, int last, int chunks);

}  // namespace weft::farm
