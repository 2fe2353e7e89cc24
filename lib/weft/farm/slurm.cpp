#include "weft/farm/slurm.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "weft/cache/ensure_directory.hpp"
#include "weft/core/atomic_file.hpp"
#include "weft/core/error.hpp"
#include "weft/farm/process.hpp"

namespace weft::farm {
namespace {

std::vector<std::string> common_args(const Job& job, const SlurmOptions& options, const std::string& name) {
  std::vector<std::string> argv = {"sbatch", "--parsable", "--job-name=" + name, "--chdir=" + job.dir};
  if (!options.partition.empty()) argv.push_back("--partition=" + options.partition);
  if (!options.time.empty()) argv.push_back("--time=" + options.time);
  if (!options.mem.empty()) argv.push_back("--mem=" + options.mem);
  return argv;
}

std::string script(const Job& job, const std::string& body) {
  return "#!/bin/bash\n# weft farm: " + kind_name(job.kind) + " in " + job.dir +
         " (written by weft farm submit; see farm.json)\n" + body;
}

}  // namespace

void write_batch_scripts(const Job& job) {
  const std::string dir = job.dir + "/slurm";
  cache::ensure_directory(dir);
  const std::string weft = shell_quote(job.weft), farm = shell_quote(job.dir);
  // The array index is a position in farm.json's task list; `weft farm task --index` maps it to the task.
  write_file_atomically(dir + "/array.sh",
                        script(job, "#SBATCH --output=" + dir + "/%x-%A_%a.out\nexec " + weft + " farm task " + farm +
                                        " --index \"$SLURM_ARRAY_TASK_ID\"\n"));
  write_file_atomically(dir + "/task.sh", script(job, "#SBATCH --output=" + dir + "/%x-%j.out\nexec " + weft +
                                                          " farm task " + farm + " \"$1\"\n"));
  chmod((dir + "/array.sh").c_str(), 0755);
  chmod((dir + "/task.sh").c_str(), 0755);
}

SlurmRecord submit_to_slurm(const Job& job, const std::vector<std::string>& ids, const SlurmOptions& options,
                            const Sbatch& sbatch, const std::function<void(const std::string&)>& submitted) {
  SlurmRecord record;
  const auto submit = [&](const std::vector<std::string>& argv) {
    const std::string id = sbatch(argv);
    record.submissions.push_back({{"argv", argv}, {"job_id", id}});
    if (submitted) submitted(id);
    return id;
  };
  std::vector<std::string> after;  // job ids the collect step waits for
  const std::string prefix = "weft-" + kind_name(job.kind);
  if (job.kind == Kind::kShot) {
    // A chain: each chunk resumes from the checkpoint the previous one left, so it starts only after it succeeded.
    std::string previous;
    for (const Task& t : job.tasks) {
      if (std::find(ids.begin(), ids.end(), t.id) == ids.end()) continue;
      std::vector<std::string> argv = common_args(job, options, prefix + "-" + t.id);
      if (!previous.empty()) argv.push_back("--dependency=afterok:" + previous);
      argv.insert(argv.end(), {job.dir + "/slurm/task.sh", t.id});
      previous = submit(argv);
      record.jobs[t.id] = previous;
      after.push_back(previous);
    }
  } else {
    std::string indices;
    std::vector<std::pair<std::string, std::size_t>> members;
    for (std::size_t k = 0; k < job.tasks.size(); ++k)
      if (std::find(ids.begin(), ids.end(), job.tasks[k].id) != ids.end()) {
        indices += (indices.empty() ? "" : ",") + std::to_string(k);
        members.emplace_back(job.tasks[k].id, k);
      }
    if (members.size() == job.tasks.size() && !members.empty()) indices = "0-" + std::to_string(members.size() - 1);
    if (!members.empty()) {
      std::vector<std::string> argv = common_args(job, options, prefix);
      argv.push_back("--array=" + indices + (options.jobs > 0 ? "%" + std::to_string(options.jobs) : ""));
      argv.push_back(job.dir + "/slurm/array.sh");
      const std::string array = submit(argv);
      for (const auto& [id, k] : members) record.jobs[id] = array + "_" + std::to_string(k);
      after.push_back(array);
    }
  }
  std::vector<std::string> argv = common_args(job, options, prefix + "-collect");
  if (!after.empty()) {
    std::string dependency = "--dependency=afterany";
    for (const std::string& id : after) dependency += ":" + id;
    argv.push_back(dependency);
  }
  argv.insert(argv.end(), {job.dir + "/slurm/task.sh", job.collect.id});
  record.jobs[job.collect.id] = submit(argv);
  return record;
}

std::string parse_sbatch_job_id(const std::string& output) {
  std::string line = output.substr(0, output.find('\n'));
  line = line.substr(0, line.find(';'));
  if (line.empty() || line.find_first_not_of("0123456789") != std::string::npos)
    throw IoError("sbatch: expected a job id from --parsable, got '" + output + "'");
  return line;
}

std::set<std::string> parse_squeue_ids(const std::string& output) {
  std::set<std::string> ids;
  std::istringstream lines(output);
  for (std::string line; std::getline(lines, line);) {
    const auto a = line.find_first_not_of(" \t"), b = line.find_last_not_of(" \t\r");
    if (a != std::string::npos) ids.insert(line.substr(a, b - a + 1));
  }
  return ids;
}

SlurmRecord read_slurm_record(const std::string& dir) {
  SlurmRecord record;
  std::ifstream f(dir + "/slurm.json");
  const nlohmann::json j = nlohmann::json::parse(f, nullptr, false);
  if (!j.is_object()) return record;
  if (j.contains("jobs") && j["jobs"].is_object()) record.jobs = j["jobs"].get<std::map<std::string, std::string>>();
  if (j.contains("submissions") && j["submissions"].is_array()) record.submissions = j["submissions"];
  return record;
}

void add_slurm_record(const std::string& dir, const SlurmRecord& record) {
  SlurmRecord all = read_slurm_record(dir);
  for (const auto& [id, job] : record.jobs) all.jobs[id] = job;
  for (const auto& s : record.submissions) all.submissions.push_back(s);
  const nlohmann::json j = {{"jobs", all.jobs}, {"submissions", all.submissions}};
  write_file_atomically(dir + "/slurm.json", j.dump(2) + "\n");
}

}  // namespace weft::farm
