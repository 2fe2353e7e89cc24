#include "weft/farm/submit.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "weft/core/error.hpp"
#include "weft/farm/build_job.hpp"
#include "weft/farm/job_statuses.hpp"
#include "weft/farm/local_scheduler.hpp"
#include "weft/farm/process.hpp"
#include "weft/farm/suite.hpp"
#include "weft/farm/wedge.hpp"
#include "weft/scene/load.hpp"
#include "weft/scene/read_text_file.hpp"

namespace weft::farm {
namespace {

namespace fs = std::filesystem;

std::string absolute(const std::string& path) { return fs::absolute(path).lexically_normal().string(); }

void check_scheduler(const std::string& scheduler) {
  if (scheduler != "slurm" && scheduler != "local")
    throw InputError("--scheduler: expected 'slurm' or 'local', got '" + scheduler + "'");
}

void write_queued(const Job& job, const std::vector<std::string>& ids) {
  for (const std::string& id : ids) {
    TaskStatus s;
    s.id = id;
    s.log = log_path(job.dir, id);
    write_status(job.dir, s);
  }
}

std::string sbatch(const std::vector<std::string>& argv) {
  const Captured r = run_captured(argv);
  std::string message = r.output;
  while (!message.empty() && (message.back() == '\n' || message.back() == ' ')) message.pop_back();
  if (r.exit_code != 0) throw IoError("sbatch failed (exit " + std::to_string(r.exit_code) + "): " + message);
  return parse_sbatch_job_id(message);
}

// Submits `ids` (and collect) to Slurm; when an sbatch fails, cancels what was submitted and rethrows.
SlurmRecord submit_slurm(const Job& job, const std::vector<std::string>& ids, const SubmitRequest& request) {
  write_batch_scripts(job);
  SlurmOptions options = request.slurm;
  options.jobs = request.jobs;
  std::vector<std::string> submitted;
  SlurmRecord record;
  try {
    record = submit_to_slurm(job, ids, options, sbatch, [&](const std::string& id) { submitted.push_back(id); });
  } catch (const IoError&) {
    if (!submitted.empty()) {
      std::vector<std::string> cancel = {"scancel"};
      cancel.insert(cancel.end(), submitted.begin(), submitted.end());
      try {
        (void)run_captured(cancel);
      } catch (const IoError&) {
      }
    }
    throw;
  }
  add_slurm_record(job.dir, record);
  return record;
}

// Runs `ids` and collect here; the outcome's summary is DIR/summary.txt as the collect step left it.
void run_here(const Job& job, const SubmitEvents& events, int jobs, SubmitOutcome& outcome) {
  LocalOptions options;
  options.jobs = std::max(1, jobs);
  options.on_end = events.on_task_end;
  if (events.on_local_start) events.on_local_start(job, outcome.ids.size(), options.jobs);
  outcome.is_local = true;
  outcome.is_done = run_local(job, outcome.ids, options);
  std::ifstream summary(job.dir + "/summary.txt");
  if (summary) outcome.summary = std::string(std::istreambuf_iterator<char>(summary), {});
}

}  // namespace

Job job_of_work(const SubmitRequest& request) {
  JobPlace place;
  place.weft = request.weft;
  place.work = absolute(request.work);
  const std::string stem = fs::path(request.work).stem().string();
  const auto dir_or = [&](const std::string& fallback) {
    return absolute(request.output_dir.empty() ? fallback : request.output_dir);
  };
  if (request.chunks > 0) {
    const scene::Scene scene = scene::load_scene(request.work);
    place.dir = dir_or("farm/" + stem);
    return shot_job(place.work, scene.frames.start, scene.frames.end, request.chunks, place);
  }
  const std::string text = scene::read_text_file(request.work, "farm work");
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  const std::string kind = j.is_object() ? j.value("kind", "") : "";
  if (kind == "wedge") {
    place.dir = dir_or(fs::path(place.work).parent_path().string());
    return wedge_job(read_wedge_manifest(request.work, j), place);
  }
  if (kind == "study") {
    place.dir = dir_or(fs::path(place.work).parent_path().string());
    return study_job(j, place);
  }
  if (j.is_object() && j.contains("scenes")) {
    const Suite suite = read_suite(request.work);
    check_golden_caches(suite);
    for (const SuiteEntry& e : suite.entries) (void)scene::load_scene(e.scene);
    place.dir = dir_or("regress/" + stem);
    return suite_job(suite, place);
  }
  if (j.is_object() && j.contains("cloths"))
    throw InputError(request.work + ": a scene; give --chunks K to farm it as a shot in K frame chunks");
  throw InputError(request.work +
                   ": expected a wedge manifest (weft wedge), a study manifest (weft study --prepare), a regression "
                   "suite (an object with \"scenes\") or a scene with --chunks K");
}

SubmitOutcome submit_work(const SubmitRequest& request, const SubmitEvents& events) {
  check_scheduler(request.scheduler);
  SubmitOutcome outcome;
  outcome.job = job_of_work(request);
  Job& job = outcome.job;
  if (request.is_suite_only && job.kind != Kind::kSuite)
    throw InputError(request.work + ": expected a regression suite (an object with \"scenes\")");
  job.scheduler = request.scheduler;
  for (const Task& t : job.tasks) outcome.ids.push_back(t.id);
  std::error_code ec;
  const bool had_dir = fs::exists(job.dir, ec), had_tasks = fs::exists(job.dir + "/tasks", ec),
             had_slurm = fs::exists(job.dir + "/slurm", ec);
  write_job(job);
  if (request.scheduler == "local") {
    run_here(job, events, request.jobs, outcome);
    return outcome;
  }
  std::vector<std::string> all = outcome.ids;
  all.push_back(job.collect.id);
  write_queued(job, all);
  try {
    outcome.record = submit_slurm(job, outcome.ids, request);
  } catch (const IoError&) {
    // Nothing was submitted for good: leave no job description, status or batch script that claims otherwise, and
    // no folder this submit made.
    if (!had_dir) {
      fs::remove_all(job.dir, ec);
      throw;
    }
    fs::remove(job_path(job.dir), ec);
    for (const std::string& id : all) {
      fs::remove(status_path(job.dir, id), ec);
      fs::remove(fs::path(status_path(job.dir, id)).parent_path(), ec);  // only when empty
    }
    if (!had_tasks) fs::remove(job.dir + "/tasks", ec);
    if (!had_slurm) fs::remove_all(job.dir + "/slurm", ec);
    throw;
  }
  return outcome;
}

SubmitOutcome resubmit_failed(const std::string& dir, const SubmitRequest& request, const SubmitEvents& events) {
  SubmitOutcome outcome;
  outcome.job = read_job(dir);
  const Job& job = outcome.job;
  const std::vector<TaskStatus> statuses = job_statuses(job);
  bool is_after_failure = false;
  for (std::size_t k = 0; k < job.tasks.size(); ++k) {
    const State s = statuses[k].state;
    // A shot's later chunks never ran after a failed one; they go again with it.
    if (s == State::kFailed || (is_after_failure && s != State::kDone)) outcome.ids.push_back(job.tasks[k].id);
    if (s == State::kFailed && job.kind == Kind::kShot) is_after_failure = true;
  }
  if (outcome.ids.empty()) return outcome;
  if (events.on_chosen) events.on_chosen(outcome.ids);
  if (job.scheduler == "local") {
    run_here(job, events, request.jobs, outcome);
    return outcome;
  }
  // Jobs of those tasks still waiting (behind a failed dependency) would run them twice.
  const SlurmRecord record = read_slurm_record(job.dir);
  std::vector<std::string> cancel = {"scancel"};
  for (const std::string& id : outcome.ids)
    if (const auto it = record.jobs.find(id); it != record.jobs.end()) cancel.push_back(it->second);
  if (cancel.size() > 1) (void)run_captured(cancel);
  std::vector<std::string> all = outcome.ids;
  all.push_back(job.collect.id);
  write_queued(job, all);
  outcome.record = submit_slurm(job, outcome.ids, request);
  return outcome;
}

}  // namespace weft::farm
